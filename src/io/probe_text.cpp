// The probe's explanations in words (probe_json.h): for the CLI, the JSON's "note" and "text", in
// the reader's language (shadelab/i18n.h).
#include <shadelab/probe_json.h>

#include <algorithm>

#include <fmt/format.h>

#include <shadelab/i18n_format.h>

namespace shadelab {

std::string describe(const LightWhy& w) {
    const std::string angle = w.spotAngle >= 0.0f ? trf("{:.1f}° from the spot axis, cutoff {:.4g}°", w.spotAngle, w.cutoff)
                                                  : std::string();
    const std::string also = angle.empty() ? std::string() : fmt::format("; {}", angle);
    switch (w.zero) {
        case LightWhy::Zero::OutsideCone: return trf("outside the cone: {} (f_spot = 0: no ambient, diffuse or specular)", angle);
        case LightWhy::Zero::FacingAway: return trf("facing away (N·L ≤ 0): no diffuse, no specular{}", also);
        case LightWhy::Zero::Shadowed: return trf("in shadow: no diffuse, no specular{}", also);
        case LightWhy::Zero::Faint:
            return trf("attenuated to f_att·f_spot = {:.3g}: its diffuse and specular terms are below 1/255{}", w.attenuation, also);
        case LightWhy::Zero::None: return angle.empty() ? std::string() : trf("inside the cone: {}", angle);
    }
    return {};
}

std::string describe(const DominantTerm& d) {
    const std::string share = trf("{:.0f} % of I", 100.0 * d.share);
    const std::string factor = *d.factor ? fmt::format(": {} = {:.3g}", d.factor, d.factorValue) : std::string();
    const bool diffuse = d.kind == DominantTerm::Kind::Diffuse;
    // One term is all there is (what rounds to 100 %): said so, not "mostly".
    if (d.share >= 0.995f) switch (d.kind) {
            case DominantTerm::Kind::None: break;
            case DominantTerm::Kind::Emission: return tr("the emission Ke alone (all of I)");
            case DominantTerm::Kind::GlobalAmbient: return tr("the global ambient term Ka·A alone (all of I)");
            case DominantTerm::Kind::Ambient:
                if (d.samples > 1) return trf("the ambient terms of area light {}'s {} samples alone (all of I)", d.sceneLight, d.samples);
                return trf("the ambient term of light {} alone, f_att·f_spot·Ka·Ia (all of I)", d.light);
            case DominantTerm::Kind::Diffuse:
            case DominantTerm::Kind::Specular:
                if (d.samples > 1)
                    return diffuse ? trf("the diffuse terms of area light {}'s {} samples alone (all of I)", d.sceneLight, d.samples)
                                   : trf("the specular terms of area light {}'s {} samples alone (all of I)", d.sceneLight, d.samples);
                return diffuse ? trf("the diffuse term of light {} alone (all of I){}", d.light, factor)
                               : trf("the specular term of light {} alone (all of I){}", d.light, factor);
        }
    switch (d.kind) {
        case DominantTerm::Kind::None: return tr("black: every term is 0");
        case DominantTerm::Kind::Emission: return trf("mostly the emission Ke ({})", share);
        case DominantTerm::Kind::GlobalAmbient: return trf("mostly the global ambient term Ka·A ({})", share);
        case DominantTerm::Kind::Ambient:
            if (d.samples > 1) return trf("mostly the ambient terms of area light {}'s {} samples ({})", d.sceneLight, d.samples, share);
            return trf("mostly the ambient term of light {}, f_att·f_spot·Ka·Ia ({})", d.light, share);
        case DominantTerm::Kind::Diffuse:
        case DominantTerm::Kind::Specular:
            if (d.samples > 1)
                return diffuse ? trf("mostly the diffuse terms of area light {}'s {} samples ({})", d.sceneLight, d.samples, share)
                               : trf("mostly the specular terms of area light {}'s {} samples ({})", d.sceneLight, d.samples, share);
            return diffuse ? trf("mostly the diffuse term of light {} ({}){}", d.light, share, factor)
                           : trf("mostly the specular term of light {} ({}){}", d.light, share, factor);
    }
    return {};
}

std::string describe(const AreaSamples& a) {
    const std::string shadowed = a.shadowed > 0 ? trf(" ({} in the shadow of an object)", a.shadowed) : std::string();
    const std::string what = a.visible == 0 ? tr("no sample reaches it: the umbra (or it faces away)")
                             : a.visible == a.samples ? tr("all reach it: fully lit")
                                                      : tr("some do: the penumbra, a soft shadow");
    return trf("area light {}: {} of its {} samples reach the point{} → {}", a.sceneLight, a.visible, a.samples, shadowed, what);
}

std::string describe(const GouraudSpecular& g) {
    const std::string vertices = trf("{:.2g}, {:.2g} and {:.2g}", g.vertex[0], g.vertex[1], g.vertex[2]);
    const float most = std::max({g.vertex[0], g.vertex[1], g.vertex[2]});
    if (most < 1e-3f && g.atPixel < 1e-3f)
        return trf("Gouraud: the vertices' {} are {}, and lit here (Phong shading) it would be {:.2g}: no highlight here either way",
                   g.factor, vertices, g.atPixel);
    if (g.atPixel > 4.0f * most + 0.01f)
        return trf("Gouraud: the vertices' {} are {}, the colours between them interpolated; lit here (Phong shading) it would be {:.2g} "
                   "— a highlight inside the face is missed",
                   g.factor, vertices, g.atPixel);
    if (most > 4.0f * g.atPixel + 0.01f)
        return trf("Gouraud: the vertices' {} are {}; lit here (Phong shading) it would be {:.2g} — a vertex's highlight is smeared "
                   "across the face",
                   g.factor, vertices, g.atPixel);
    return trf("Gouraud: the vertices' {} are {}; lit here (Phong shading) it would be {:.2g}: interpolating the colours is close",
               g.factor, vertices, g.atPixel);
}

std::string describeKind(const PunctualLight& l, const LightTerms& t) {
    const std::string att = fmt::format("f_att = 1/({} + {}·D + {}·D²) = {:.3g}", l.attenuation.a, l.attenuation.b, l.attenuation.c, t.inc.fAtt);
    if (l.sample >= 0) return trf("a sample of area light {} (a distributed point light): D = {:.3g}, {}", l.source, t.inc.distance, att);
    switch (l.type) {
        case PunctualLight::Type::Directional: return tr("directional light: the same L everywhere, no distance, so no attenuation (f_att = 1)");
        case PunctualLight::Type::Point: return trf("positional light: L from the point to the light, D = {:.3g}, {}", t.inc.distance, att);
        case PunctualLight::Type::Spot:
            return trf("spotlight: a positional light that shines only inside its cone: D = {:.3g}, {}, f_spot = {:.3g}", t.inc.distance, att,
                       t.inc.fSpot);
    }
    return {};
}

std::string describe(const ProbeSupersample& s, const std::array<std::uint8_t, 3>& pixel) {
    return trf("the pixel is the mean of {0} samples ({1} × {1}, render.supersample {1}): ({2}, {3}, {4}); the samples range from "
               "({5}, {6}, {7}) to ({8}, {9}, {10}); the terms are those of the sample nearest the pixel centre, ({11}, {12}) of the "
               "samples' image, whose 8-bit value is ({13}, {14}, {15})",
               s.k * s.k, s.k, pixel[0], pixel[1], pixel[2], s.min[0], s.min[1], s.min[2], s.max[0], s.max[1], s.max[2], s.sampleX,
               s.sampleY, s.sample[0], s.sample[1], s.sample[2]);
}

}  // namespace shadelab
