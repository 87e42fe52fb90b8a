// A scene built in code, rendered by the CPU renderer, one pixel explained: shadelab as a library.
#include <cstdio>

#include <shadelab/backend.h>
#include <shadelab/material.h>
#include <shadelab/png.h>
#include <shadelab/probe.h>
#include <shadelab/shapes.h>

int main() {
    using namespace shadelab;
    Scene scene;
    scene.image = {320, 240, Rgb(0.05f)};
    scene.camera.eye = {0.0f, 0.5f, 4.0f};
    scene.lights.push_back(PointLight{{2.0f, 3.0f, 4.0f}, {Rgb(0.0f), Rgb(1.0f), Rgb(1.0f)}, {}});
    Object sphere;
    sphere.shape = "sphere";
    sphere.mesh = makeSphere(1.0f, 48, 24);
    sphere.material = *findMaterialPreset("ruby");
    sphere.materialName = "ruby";
    scene.objects.push_back(sphere);

    const Image image = makeRenderer("cpu", {})->render(scene);
    writePngAtomic("hello.png", image);
    const ProbeResult p = probePixel(scene, 160, 120);
    std::printf("pixel (160, 120): %s, I = (%.4f, %.4f, %.4f), 8-bit (%d, %d, %d) = the image's (%d, %d, %d)\n",
                p.hit ? p.material.c_str() : "background", p.color.r, p.color.g, p.color.b, p.rgb8[0], p.rgb8[1], p.rgb8[2],
                image.pixel(160, 120)[0], image.pixel(160, 120)[1], image.pixel(160, 120)[2]);
    return p.rgb8[0] == image.pixel(160, 120)[0] ? 0 : 1;
}
