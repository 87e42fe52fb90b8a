// shadelab/shapes.h — the built-in shapes of scene files (docs/scene-format.md), centred at the origin, y up.
//
// Every shape carries its exact normals, split at creases (cube edges, cylinder and cone rims),
// and counter-clockwise front faces. Faces are the natural polygons (quads of a UV sphere, a
// cylinder cap as one polygon), so flat shading shows the facets a student expects.
#pragma once

#include <string>
#include <string_view>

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

/// A scene file's "shape" as a reader sees it: the name itself, or in Korean the shape's word
/// ("sphere" is 구; a name that is not a shape is itself).
std::string shapeDisplayName(std::string_view shape);

}  // namespace shadelab
