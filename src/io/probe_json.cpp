#include <shadelab/probe_json.h>

#include <cmath>

#include <shadelab/names.h>

namespace shadelab {

namespace {

using J = nlohmann::ordered_json;

J vec(Vec3 v) { return J::array({v.x, v.y, v.z}); }

J terms(const LightTerms& t, const PunctualLight& l, const Reflection& r, bool shadows) {
    J j;
    j["L"] = vec(t.inc.L);
    j["D"] = t.inc.distance;  // 0 for directional lights (no position)
    j["f_att"] = t.inc.fAtt;
    j["f_spot"] = t.inc.fSpot;
    j["NoL"] = t.NoL;
    switch (r.model) {
        case ReflectionModel::Lambert: break;
        case ReflectionModel::Phong:
            j["R"] = vec(t.R);
            j["RoV"] = t.RoV;
            j["specular_factor"] = t.specFactor;
            break;
        case ReflectionModel::OrenNayar:
            j["oren_nayar"] = t.orenNayar;
            [[fallthrough]];
        case ReflectionModel::BlinnPhong:
            j["H"] = vec(t.H);
            j["NoH"] = t.NoH;
            j["specular_factor"] = t.specFactor;
            break;
        case ReflectionModel::CookTorrance:
            j["H"] = vec(t.H);
            j["NoH"] = t.NoH;
            j["NoV"] = t.NoV;
            j["VoH"] = t.VoH;
            j["microfacet"] = {{"D", t.D}, {"G", t.G}, {"F", vec(t.F)}};
            break;
    }
    j["ambient"] = vec(t.ambient);
    j["diffuse"] = vec(t.diffuse);
    j["specular"] = vec(t.specular);
    if (shadows) {
        j["shadowed"] = t.shadowed;
        if (t.shadowed && t.occluder >= 0) j["occluder"] = t.occluder;
    }
    // Why its terms are what they are (probe.h: LightWhy).
    const LightWhy why = explainLight(l, t);
    j["why"] = std::string(nameOf(why.zero));
    if (why.spotAngle >= 0.0f) {
        // To 1e-4°: the cutoff is stored as its cosine, and comes back as 28.000003 unrounded.
        j["spot_angle"] = std::round(why.spotAngle * 1e4) / 1e4;
        j["cutoff"] = std::round(why.cutoff * 1e4) / 1e4;
    }
    if (const std::string note = describe(why); !note.empty()) j["note"] = note;
    return j;
}

J evaluation(const Evaluation& e, Rgb clamped, const std::vector<PunctualLight>& ls, const Reflection& r, bool shadows) {
    J j;
    j["P"] = vec(e.at.P);
    j["N"] = vec(e.at.N);
    j["V"] = vec(e.at.V);
    j["emission"] = vec(e.emission);
    j["global_ambient"] = vec(e.globalAmbient);
    J lights = J::array();
    for (std::size_t i = 0; i < e.lights.size(); ++i) lights.push_back(terms(e.lights[i], ls[i], r, shadows));
    j["lights"] = lights;
    j["sum"] = vec(e.sum);
    j["clamped"] = vec(clamped);
    return j;
}

}  // namespace

J probeToJson(const ProbeResult& r) {
    J j;
    j["pixel"] = {r.x, r.y};
    j["hit"] = r.hit;
    j["encoding"] = std::string(nameOf(r.srgb ? Encoding::Srgb : Encoding::Linear));
    if (r.supersample) {
        // The pixel is the mean of k² samples; what follows explains the one nearest its centre.
        const ProbeSupersample& s = *r.supersample;
        auto bytes = [](const std::array<std::uint8_t, 3>& b) { return J::array({b[0], b[1], b[2]}); };
        j["supersample"] = {{"k", s.k},
                            {"samples", s.k * s.k},
                            {"sample", {s.sampleX, s.sampleY}},
                            {"sample_rgb8", bytes(s.sample)},
                            {"min", bytes(s.min)},
                            {"max", bytes(s.max)},
                            {"text", describe(s, r.rgb8)}};
    }
    if (!r.hit) {
        j["background"] = vec(r.background);
        j["color"] = vec(r.color);
        j["clamped"] = vec(r.clamped);
        j["rgb8"] = {r.rgb8[0], r.rgb8[1], r.rgb8[2]};
        j["lights"] = J::array();
        return j;
    }
    j["object"] = {{"index", r.object}, {"shape", r.shape}, {"material", r.material}, {"face", r.face},
                   {"triangle", r.triangle}, {"front_facing", r.frontFacing}};
    j["shading"] = std::string(nameOf(r.shading));
    j["reflection"] = std::string(nameOf(r.reflection.model));
    if (r.reflection.model == ReflectionModel::CookTorrance)
        j["microfacet"] = {{"distribution", std::string(nameOf(r.reflection.microfacet.distribution))},
                           {"geometry", std::string(nameOf(r.reflection.microfacet.geometry))}};
    // The point, normal and view vector the equation used: at the pixel (phong), at the face's
    // lighting point (flat), or per vertex (gouraud, in "vertices").
    const char* normal = r.shading == ShadingMode::Phong ? "interpolated"
                         : r.shading == ShadingMode::Gouraud ? "vertex" : "face";
    J surface;
    surface["P_pixel"] = vec(r.position);
    surface["normal"] = normal;
    if (r.shading != ShadingMode::Gouraud) {
        surface["P"] = vec(r.evaluations[0].at.P);
        surface["N"] = vec(r.evaluations[0].at.N);
        surface["V"] = vec(r.evaluations[0].at.V);
    }
    j["surface"] = surface;

    // One entry per light (area lights: one per sample, with their sums in "area_lights").
    J lights = J::array();
    for (std::size_t i = 0; i < r.lights.size(); ++i) {
        const PunctualLight& l = r.lights[i];
        J e;
        e["index"] = i;
        e["type"] = l.sample >= 0 ? "area sample" : std::string(nameOf(l.type));
        e["source"] = l.source;
        if (l.sample >= 0) e["sample"] = l.sample;
        if (l.type != PunctualLight::Type::Directional) e["position"] = vec(l.position);
        else e["direction"] = vec(l.direction);
        if (r.shading == ShadingMode::Gouraud) {
            J per = J::array();
            for (const auto& ev : r.evaluations) per.push_back(terms(ev.lights[i], l, r.reflection, r.shadows));
            e["per_vertex"] = per;
        } else {
            e["terms"] = terms(r.evaluations[0].lights[i], l, r.reflection, r.shadows);
        }
        lights.push_back(e);
    }
    j["lights"] = lights;

    J areas = J::array();
    for (std::size_t i = 0; i < r.lights.size();) {
        if (r.lights[i].sample < 0) {
            ++i;
            continue;
        }
        const int source = r.lights[i].source;
        J a;
        a["source"] = source;
        a["samples"] = 0;
        J perEval = J::array();
        std::size_t end = i;
        while (end < r.lights.size() && r.lights[end].source == source) ++end;
        for (const auto& ev : r.evaluations) {
            Rgb amb(0.0f), dif(0.0f), spec(0.0f);
            for (std::size_t k = i; k < end; ++k) {
                amb += ev.lights[k].ambient;
                dif += ev.lights[k].diffuse;
                spec += ev.lights[k].specular;
            }
            perEval.push_back({{"ambient", vec(amb)}, {"diffuse", vec(dif)}, {"specular", vec(spec)}});
        }
        a["samples"] = end - i;
        if (r.shading == ShadingMode::Gouraud) a["per_vertex"] = perEval;
        else a["sum"] = perEval[0];
        areas.push_back(a);
        i = end;
    }
    if (!areas.empty()) j["area_lights"] = areas;

    if (r.shading == ShadingMode::Gouraud) {
        J vertices = J::array();
        for (std::size_t k = 0; k < 3; ++k) {
            J vj = evaluation(r.evaluations[k], r.evaluationsClamped[k], r.lights, r.reflection, r.shadows);
            vj["weight"] = r.weights[static_cast<int>(k)];
            vertices.push_back(vj);
        }
        j["vertices"] = vertices;
    } else {
        const Evaluation& e = r.evaluations[0];
        j["emission"] = vec(e.emission);
        j["global_ambient"] = vec(e.globalAmbient);
        if (r.shading == ShadingMode::Flat) {
            j["lit_point"] = vec(e.at.P);
            j["flat_source"] = std::string(nameOf(r.flatSource));
        }
    }
    if (r.texture) {
        const ProbeTexture& t = *r.texture;
        J tj;
        tj["file"] = t.name;
        tj["size"] = {t.width, t.height};
        tj["levels"] = t.levels;
        tj["st"] = {t.sample.st.x, t.sample.st.y};
        tj["rho"] = t.sample.rho;
        if (std::isfinite(t.sample.lambda)) tj["lambda"] = t.sample.lambda;
        else tj["lambda"] = nullptr;  // ρ = 0
        tj["level"] = {t.sample.level, t.sample.level2};
        tj["mix"] = t.sample.mix;
        tj["texel"] = vec(t.sample.value);
        tj["kd"] = vec(t.kd);
        if (r.shading != ShadingMode::Phong) {
            tj["rest"] = vec(t.rest);
            tj["diffuse"] = vec(t.diffuse);
        }
        j["texture"] = tj;
    }
    j["color"] = vec(r.color);
    j["clamped"] = vec(r.clamped);
    j["rgb8"] = {r.rgb8[0], r.rgb8[1], r.rgb8[2]};
    // The term that makes most of the colour (probe.h: DominantTerm).
    const DominantTerm d = dominantTerm(r);
    J dj;
    dj["term"] = std::string(nameOf(d.kind));
    if (d.light >= 0) {
        dj["light"] = d.light;
        dj["scene_light"] = d.sceneLight;
        if (d.samples > 1) dj["samples"] = d.samples;
    }
    dj["share"] = d.share;
    if (*d.factor) {
        dj["factor"] = d.factor;
        dj["factor_value"] = d.factorValue;
    }
    dj["text"] = describe(d);
    j["dominant"] = dj;
    return j;
}

}  // namespace shadelab
