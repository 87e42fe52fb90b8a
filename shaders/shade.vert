// shade.vert — world-space vertices in, clip space out. Gouraud and flat colours are lit
// here, per vertex (flat: at the face's lighting point, the same for all its vertices), with
// shadePoint, then clamped as GL clamps vertex colours (§2.14.6). Mirror of prepareScene.

in vec3 aPosition;  // world space
in vec3 aNormal;    // world space, unit
in vec3 aFlatP;     // flat shading: the face centroid or its last vertex
in vec3 aFlatN;     // flat shading: the face normal or that vertex's normal

uniform mat4 uViewProj;
uniform vec3 uEye;
uniform vec3 uBackward;
uniform bool uLocalViewer;
uniform vec3 uAmbient;
uniform Material uMaterial;
uniform int uModel;
uniform int uDistribution;
uniform int uGeometry;
uniform int uShading;  // 0 flat, 1 gouraud, 2 phong
uniform bool uTwoSided;

out vec3 vP;
out vec3 vN;
out vec3 vFront;
out vec3 vBack;
flat out vec3 vFlatFront;
flat out vec3 vFlatBack;

vec3 viewVector(vec3 p) { return uLocalViewer ? normalize(uEye - p) : uBackward; }

void main() {
    gl_Position = uViewProj * vec4(aPosition, 1.0);
    vP = aPosition;
    vN = aNormal;
    vFront = vec3(0.0);
    vBack = vec3(0.0);
    vFlatFront = vec3(0.0);
    vFlatBack = vec3(0.0);
    if (uShading == 1) {
        vec3 V = viewVector(aPosition);
        vFront = saturate(shadePoint(aPosition, aNormal, V, uMaterial, uModel, uDistribution, uGeometry, uAmbient));
        vBack = uTwoSided ? saturate(shadePoint(aPosition, -aNormal, V, uMaterial, uModel, uDistribution, uGeometry, uAmbient))
                          : vFront;
    } else if (uShading == 0) {
        vec3 V = viewVector(aFlatP);
        vFlatFront = saturate(shadePoint(aFlatP, aFlatN, V, uMaterial, uModel, uDistribution, uGeometry, uAmbient));
        vFlatBack = uTwoSided ? saturate(shadePoint(aFlatP, -aFlatN, V, uMaterial, uModel, uDistribution, uGeometry, uAmbient))
                              : vFlatFront;
    }
}
