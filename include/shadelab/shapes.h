// shadelab/shapes.h — the built-in shapes of scene files (docs/scene-format.md), centred at the origin, y up.
//
// Every shape carries its exact normals, split at creases (cube edges, cylinder and cone rims),
// and counter-clockwise front faces. Faces are the natural polygons (quads of a UV sphere, a
// cylinder cap as one polygon), so flat shading shows the facets a student expects.
#pragma once

#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <shadelab/mesh.h>

namespace shadelab {

Mesh makeSphere(float radius, int segments, int rings);
Mesh makeIcosphere(float radius, int subdivisions);
Mesh makeCube(float size);
Mesh makePlane(float size, int subdivisions);  ///< xz-plane, facing +y
Mesh makeCylinder(float radius, float height, int segments);
Mesh makeCone(float radius, float height, int segments);
Mesh makeTorus(float majorRadius, float minorRadius, int segments, int rings);
/// Newell's teapot from its 32 bicubic Bézier patches, turned y-up, base on y = 0, spout
/// towards +x, scaled so that its height is `size`; `subdivisions` segments per patch edge.
Mesh makeTeapot(float size, int subdivisions);

/// One key of a built-in shape, as the scene file spells it. A size (`integer` false) is any
/// number > 0; a count is an integer in [min, max]. The viewer's slider spans [sliderMin,
/// sliderMax], a practical part of that range.
struct ShapeParam {
    const char* key;
    double def;
    bool integer = false;
    double min = 0.0, max = 0.0;
    double sliderMin = 0.01, sliderMax = 100.0;
};

/// A built-in shape: its name, its keys in the order `make` takes their values, and the function
/// that tessellates it. The one spelling of the shapes: the scene reader, its cache key, the
/// viewer's panel and docs/scene-format.md (a test compares them) all read it.
struct ShapeSpec {
    const char* name;
    std::vector<ShapeParam> params;
    Mesh (*make)(std::span<const double> values);
};

/// Every built-in shape ("mesh", a model file, is the scene reader's own).
const std::vector<ShapeSpec>& shapeTable();
/// The shape of that name, or nullptr.
const ShapeSpec* findShape(std::string_view name);

/// A scene file's "shape" as a reader sees it: the name itself, or in Korean the shape's word
/// ("sphere" is 구; a name that is not a shape is itself).
std::string shapeDisplayName(std::string_view shape);

}  // namespace shadelab
