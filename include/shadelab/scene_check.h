// shadelab/scene_check.h — warnings for plausible mistakes in a scene that is valid.
//
// A scene can be correct and still not show what its author meant: a spot cutoff given in
// radians, a light behind every surface, a Gouraud floor too coarse for the spot that lights
// it. checkScene looks for these and says what it found, where in the scene file, and why the
// image will look as it does; the CLI prints each warning on stderr (`shadelab check SCENE`,
// --no-warnings, --warnings-as-errors). What each warning tests is in docs/warnings.md.
#pragma once

#include <string>
#include <vector>

#include <shadelab/scene.h>

namespace shadelab {

struct SceneWarning {
    enum class Kind {
        NarrowCutoff,      ///< a spot cutoff below 2°
        LightReachesNone,  ///< a light reaches no object
        ObjectUnlit,       ///< an object no light reaches
        TooCoarseGouraud,  ///< a Gouraud object's vertices all outside a spot's cone that falls on it
        ShininessZero,     ///< shininess 0 with Ks ≠ 0
        Saturates,         ///< most of an object's visible surface passes 1
        ModelFile,         ///< a model file breaks its format's rules (Scene::modelWarnings)
        BeyondFloat,       ///< a triangle reaches past 10⁶ times the depth of its nearest point in view
    };
    Kind kind = Kind::NarrowCutoff;
    /// Key paths of the scene file the warning is about, best first ("materials.shiny.shininess",
    /// then "objects.2.material"): it is located at the first one the file gives.
    std::vector<std::string> paths;
    std::string message;
};

/// The warnings for `scene`, in the order: lights, then objects. Shadows are not considered (a
/// light that reaches an object only through an occluder still counts as reaching it).
std::vector<SceneWarning> checkScene(const Scene& scene);

}  // namespace shadelab
