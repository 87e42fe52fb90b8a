// The probe's explanations in words (probe_json.h): for the CLI, the JSON's "note" and "text".
#include <shadelab/probe_json.h>

#include <fmt/format.h>

namespace shadelab {

std::string describe(const LightWhy& w) {
    const std::string angle = w.spotAngle >= 0.0f
                                  ? fmt::format("{:.1f}° from the spot axis, cutoff {:.4g}°", w.spotAngle, w.cutoff)
                                  : std::string();
    const std::string also = angle.empty() ? std::string() : fmt::format("; {}", angle);
    switch (w.zero) {
        case LightWhy::Zero::OutsideCone: return fmt::format("outside the cone: {} (f_spot = 0: no ambient, diffuse or specular)", angle);
        case LightWhy::Zero::FacingAway: return fmt::format("facing away (N·L ≤ 0): no diffuse, no specular{}", also);
        case LightWhy::Zero::Shadowed: return fmt::format("in shadow: no diffuse, no specular{}", also);
        case LightWhy::Zero::Faint:
            return fmt::format("attenuated to f_att·f_spot = {:.3g}: its diffuse and specular terms are below 1/255{}", w.attenuation, also);
        case LightWhy::Zero::None: return angle.empty() ? std::string() : fmt::format("inside the cone: {}", angle);
    }
    return {};
}

std::string describe(const DominantTerm& d) {
    const std::string share = fmt::format("{:.0f} % of I", 100.0 * d.share);
    const std::string factor = *d.factor ? fmt::format(": {} = {:.3g}", d.factor, d.factorValue) : std::string();
    switch (d.kind) {
        case DominantTerm::Kind::None: return "black: every term is 0";
        case DominantTerm::Kind::Emission: return fmt::format("mostly the emission Ke ({})", share);
        case DominantTerm::Kind::GlobalAmbient: return fmt::format("mostly the global ambient term Ka·A ({})", share);
        case DominantTerm::Kind::Ambient:
            if (d.samples > 1) return fmt::format("mostly the ambient terms of area light {}'s {} samples ({})", d.sceneLight, d.samples, share);
            return fmt::format("mostly the ambient term of light {}, f_att·f_spot·Ka·Ia ({})", d.light, share);
        case DominantTerm::Kind::Diffuse:
        case DominantTerm::Kind::Specular: {
            const char* kind = d.kind == DominantTerm::Kind::Diffuse ? "diffuse" : "specular";
            if (d.samples > 1) return fmt::format("mostly the {} terms of area light {}'s {} samples ({})", kind, d.sceneLight, d.samples, share);
            return fmt::format("mostly the {} term of light {} ({}){}", kind, d.light, share, factor);
        }
    }
    return {};
}

}  // namespace shadelab
