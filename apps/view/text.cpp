#include "text.h"

#include <algorithm>
#include <cstring>
#include <map>
#include <string_view>

namespace shadelab::view {

namespace {

Language current = Language::English;
std::vector<std::string> missing;

// English → Korean. The chapter's own terms where it has them (주변광 ambient, 난반사 diffuse,
// 정반사 specular, 감쇠 attenuation, 스폿 광원 spot light, 법선 normal, 정점 vertex).
const std::map<std::string_view, const char*>& table() {
    static const std::map<std::string_view, const char*> t = {
        {" (faces away)", " (등지고 있음)"},
        {"(N·H)^n against the angle between N and H", "N과 H 사이 각도에 따른 (N·H)^n"},
        {"(R·V)^n against the angle between R and V", "R과 V 사이 각도에 따른 (R·V)^n"},
        {"(scene's)", "(장면 설정)"},
        {"1 2 3", "1 2 3"},
        {"8-bit", "8비트"},
        {"A scene file's path; a file dropped on the window opens too", "장면 파일 경로. 창에 파일을 끌어다 놓아도 열립니다"},
        {"Add light", "광원 추가"},
        {"Attenuation a, b, c", "감쇠 a, b, c"},
        {"Cancel", "취소"},
        {"Cone", "원뿔"},
        {"Cook-Torrance: α = roughness²; Oren-Nayar: σ in radians", "Cook-Torrance: α = 거칠기², Oren-Nayar: σ (라디안)"},
        {"Ctrl+Q", "Ctrl+Q"},
        {"Ctrl+S", "Ctrl+S"},
        {"Cull back faces", "후면 제거"},
        {"Cutoff (degrees)", "차단각 (도)"},
        {"D against the angle between N and H", "N과 H 사이 각도에 따른 D"},
        {"Direction", "방향"},
        {"Discard", "버리기"},
        {"Draw the lights in the view; drag one to move it (M)", "뷰에 광원을 표시합니다. 끌어서 옮길 수 있습니다 (M)"},
        {"Edge u", "변 u"},
        {"Edge v", "변 v"},
        {"Encoding", "인코딩"},
        {"English or Korean", "영어 또는 한국어"},
        {"F1", "F1"},
        {"File", "파일"},
        {"Fit to scene", "장면에 맞추기"},
        {"Flat source", "플랫 셰이딩 기준점"},
        {"GL default material", "GL 기본 재질"},
        {"GL's LIGHT_MODEL_AMBIENT: Ka·A is added at every point", "GL의 LIGHT_MODEL_AMBIENT: 모든 점에 Ka·A가 더해집니다"},
        {"Global ambient A", "전역 주변광 A"},
        {"Gouraud: lit at the three vertices, the colours interpolated", "구로: 세 정점에서 조명을 계산하고 색을 보간"},
        {"Keys and mouse (F1)", "키와 마우스 (F1)"},
        {"L", "L"},
        {"Language", "언어"},
        {"Light", "광원"},
        {"Light back faces with the flipped normal", "뒤집은 법선으로 뒷면도 조명합니다"},
        {"Light markers", "광원 표시"},
        {"Lights", "광원"},
        {"M", "M"},
        {"Material preset", "재질 프리셋"},
        {"Microfacet D", "미세면 D"},
        {"Microfacet G", "미세면 G"},
        {"N·L", "N·L"},
        {"Object", "물체"},
        {"Object reflection", "물체의 반사 모델"},
        {"Object shading", "물체의 셰이딩"},
        {"Objects and materials", "물체와 재질"},
        {"Open", "열기"},
        {"Open demo scene", "예제 장면 열기"},
        {"Open figure", "그림 열기"},
        {"P", "P"},
        {"Phong: the normal interpolated and renormalized, lit at this pixel", "퐁: 법선을 보간해 다시 정규화하고 이 픽셀에서 조명을 계산"},
        {"Position", "위치"},
        {"Probe: the equation at this pixel", "프로브: 이 픽셀의 조명 방정식"},
        {"R", "R"},
        {"Reflection", "반사 모델"},
        {"Remove light", "광원 삭제"},
        {"Render", "렌더링"},
        {"Renderer", "렌더러"},
        {"Reset camera", "카메라 초기화"},
        {"Rotate (degrees)", "회전 (도)"},
        {"Roughness", "거칠기"},
        {"Samples", "샘플 수"},
        {"Save", "저장"},
        {"Scale", "크기"},
        {"Scene and view", "장면과 뷰"},
        {"Screenshot", "스크린샷"},
        {"Shading", "셰이딩"},
        {"Shape", "형태"},
        {"Shadowing and masking", "그림자와 가림"},
        {"Shininess n", "광택 지수 n"},
        {"Specular lobe and attenuation", "정반사 로브와 감쇠"},
        {"Split view", "분할 보기"},
        {"Spot exponent", "스폿 지수"},
        {"The 24 classic OpenGL materials, the 6 metals and the scene's own", "고전 OpenGL 재질 24가지, 금속 6가지, 장면의 재질"},
        {"The camera of the file as it was opened (R)", "파일을 열었을 때의 카메라 (R)"},
        {"The chapter's figures from the gallery, their panels side by side", "갤러리의 장 그림들, 패널을 나란히"},
        {"The distribution of microfacet normals", "미세면 법선의 분포"},
        {"The exponent of (R·V)^n or (N·H)^n", "(R·V)^n 또는 (N·H)^n의 지수"},
        {"The language of every label (L)", "모든 이름표의 언어 (L)"},
        {"The same scene in two or three settings side by side; drag the divider", "같은 장면을 두세 가지 설정으로 나란히. 경계선을 끌어 옮깁니다"},
        {"The specular model of eq. 10.7 (and Oren-Nayar's diffuse)", "식 10.7의 정반사 모델 (그리고 Oren-Nayar 난반사)"},
        {"The way the light travels", "빛이 나아가는 방향"},
        {"Translate", "이동"},
        {"Two-sided", "양면 조명"},
        {"Type", "종류"},
        {"Unsaved changes", "저장하지 않은 변경"},
        {"Viewer", "관찰자"},
        {"Without a cone (cutoff 180) a spot light shines everywhere, f_spot = 1", "원뿔이 없으면 (차단각 180) 스폿 광원은 모든 방향을 비춥니다, f_spot = 1"},
        {"Writes the scene (with the view's size) to the path above", "장면을 (뷰 크기로) 위 경로에 저장합니다"},
        {"Writes the 3D view as a PNG (<scene>-view.png) in the current folder", "3D 뷰를 PNG로 (<장면>-view.png) 현재 폴더에 저장합니다"},
        {"a directional light is not attenuated", "방향성 광원은 감쇠하지 않습니다"},
        {"all three", "세 가지 모두"},
        {"ambient", "주변광"},
        {"as the cpu reference computes it; arrows in the view: N white, L yellow, V cyan, R magenta, H green",
         "cpu 기준 렌더러의 계산. 뷰의 화살표: N 흰색, L 노랑, V 청록, R 자홍, H 초록"},
        {"centroid: the face lit at its centre (the chapter); provoking: GL's last vertex", "centroid: 면의 중심에서 조명 (이 장), provoking: GL의 마지막 정점"},
        {"clamped", "클램프한 값"},
        {"click", "클릭"},
        {"colour", "색"},
        {"cos θ: no specular lobe", "cos θ: 정반사 로브 없음"},
        {"diffuse", "난반사"},
        {"drag a divider", "경계선 끌기"},
        {"drag a light marker", "광원 표시 끌기"},
        {"emission", "방출"},
        {"f_att", "f_att"},
        {"f_att = 1 / (a + b·D + c·D²) (eq. 10.6)", "f_att = 1 / (a + b·D + c·D²) (식 10.6)"},
        {"f_spot", "f_spot"},
        {"f_spot = max(-L·S, 0)^exponent inside the cone", "원뿔 안에서 f_spot = max(-L·S, 0)^지수"},
        {"face", "면"},
        {"flat: one colour for the face", "플랫: 면 하나에 한 가지 색"},
        {"flat: one colour per face; gouraud: colours at the vertices, interpolated; phong: normals interpolated, lit per pixel",
         "플랫: 면마다 한 색, 구로: 정점의 색을 보간, 퐁: 법선을 보간해 픽셀마다 조명"},
        {"frames/s", "프레임/초"},
        {"last drawn in", "마지막 그리기"},
        {"Figure", "그림"},
        // Scene-file names, shown after the name in Korean menus
        {"flat", "플랫"},
        {"gouraud", "구로"},
        {"phong", "퐁"},
        {"lambert", "램버트"},
        {"blinn-phong", "블린-퐁"},
        {"cook-torrance", "쿡-토런스"},
        {"oren-nayar", "오렌-네이어"},
        {"beckmann", "베크만"},
        {"ggx", "GGX"},
        {"smith", "스미스"},
        {"local", "가까운 관찰자"},
        {"infinite", "무한히 먼 관찰자"},
        {"centroid", "면의 중심"},
        {"provoking", "마지막 정점"},
        {"linear", "선형"},
        {"srgb", "sRGB"},
        {"point", "점광원"},
        {"directional", "방향성 광원"},
        {"spot", "스폿 광원"},
        {"area", "면광원"},
        {"gl: OpenGL 3.3 shaders; cpu: the reference renderer, shown as a texture; gl-fixed: the legacy fixed-function pipeline (1, 2, 3)",
         "gl: OpenGL 3.3 셰이더, cpu: 기준 렌더러 (텍스처로 표시), gl-fixed: 옛 고정 기능 파이프라인 (1, 2, 3)"},
        {"height", "높이"},
        {"intensity", "세기"},
        {"left drag", "왼쪽 끌기"},
        {"light", "광원"},
        {"light markers on or off", "광원 표시 켜기/끄기"},
        {"linear in D", "1차 (D)"},
        {"linear: GL's default; srgb: brighter on a projector", "linear: GL 기본값, srgb: 프로젝터에서 더 밝게"},
        {"local: V towards the eye at every point; infinite: one V for the whole image", "local: 점마다 눈을 향한 V, infinite: 화면 전체에 하나의 V"},
        {"major_radius", "큰 반지름"},
        {"material", "재질"},
        {"minor_radius", "작은 반지름"},
        {"move the light", "광원 옮기기"},
        {"move the split", "분할 옮기기"},
        {"no surface: the background", "표면 없음: 배경"},
        {"constant", "상수"},
        {"nu × nv point lights at the cells' centres, each with 1/(nu·nv) of the intensity",
         "칸의 중심마다 점광원 nu × nv개, 각각 세기의 1/(nu·nv)"},
        {"object", "물체"},
        {"opened {}", "{} 열림"},
        {"orbit the camera round its target", "카메라를 목표점 둘레로 회전"},
        {"pan", "평행 이동"},
        {"pixel", "픽셀"},
        {"point, directional, spot or area (distributed point lights)", "점광원, 방향성 광원, 스폿 광원, 면광원 (분산 점광원)"},
        {"probe the pixel: the equation, term by term", "픽셀 프로브: 방정식을 항별로"},
        {"quadratic in D", "2차 (D²)"},
        {"quit", "끝내기"},
        {"radius", "반지름"},
        {"reflection", "반사"},
        {"renderer gl, cpu, gl-fixed", "렌더러 gl, cpu, gl-fixed"},
        {"reset the camera", "카메라 초기화"},
        {"right or middle drag", "오른쪽 또는 가운데 끌기"},
        {"rings", "고리 수"},
        {"save the scene", "장면 저장"},
        {"saved {}", "{} 저장됨"},
        {"screenshot {}", "스크린샷 {}"},
        {"segments", "분할 수"},
        {"shading", "셰이딩"},
        {"size", "크기"},
        {"specular", "정반사"},
        {"subdivisions", "세분 횟수"},
        {"sum", "합"},
        {"the lobe and attenuation plots", "로브와 감쇠 그래프"},
        {"this list", "이 목록"},
        {"vertex", "정점"},
        {"weight", "가중치"},
        {"wheel", "휠"},
        {"zoom", "확대/축소"},
        {"{} has changes that are not saved.", "{}에 저장하지 않은 변경이 있습니다."},
    };
    return t;
}

}  // namespace

void setLanguage(Language l) { current = l; }
Language language() { return current; }

const char* tr(const char* english) {
    if (current == Language::English) return english;
    const auto& t = table();
    const auto it = t.find(english);
    if (it != t.end()) return it->second;
    if (std::find(missing.begin(), missing.end(), english) == missing.end()) missing.emplace_back(english);
    return english;
}

const std::vector<std::string>& untranslated() { return missing; }

std::vector<const char*> koreanTexts() {
    std::vector<const char*> out;
    for (const auto& [en, ko] : table()) out.push_back(ko);
    out.push_back("한국어");
    return out;
}

}  // namespace shadelab::view
