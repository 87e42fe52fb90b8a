#include <cstdio>
#include <filesystem>
#include <memory>
#include <sstream>

#include <fmt/format.h>

#include <shadelab/error.h>
#include <shadelab/gallery.h>

#include "commands.h"
#include "util/data_dir.h"

namespace shadelab::cli {

Command addGallery(CLI::App& app) {
    auto* cmd = app.add_subcommand("gallery", "Render every figure of the chapter, labelled, with index.html");
    cmd->footer(
        "Writes fig10-NN.png for each figure (figures that belong together also share one image,\n"
        "fig10-AA-BB.png), gallery.json and a self-contained index.html into DIR. The figures are\n"
        "described by scenes/gallery/figures.json and rendered from the scene files beside it.\n"
        "Examples:\n"
        "  shadelab gallery -o out/gallery\n"
        "  shadelab gallery -o out/gallery --only 10-29,10-50 --backend gl");
    auto o = std::make_shared<GalleryOptions>();
    auto only = std::make_shared<std::string>();
    cmd->add_option("-o,--output", o->outDir, "Output folder (created if needed)")->required();
    cmd->add_option("--backend", o->backend, "Renderer for the panels: cpu or gl")->check(CLI::IsMember({"cpu", "gl"}));
    cmd->add_option("--only", *only, "Only these figures, by number: e.g. 10-29,10-50");
    cmd->add_option("--scenes", o->sceneDir, "Folder with figures.json and the figure scenes (default: scenes/gallery)");
    cmd->add_option("--threads", o->threads, "Worker threads for the CPU renderer (0: one per core)")->check(CLI::Range(0, 1024));
    return {cmd, [o, only] {
                if (o->sceneDir.empty()) {
                    o->sceneDir = std::filesystem::exists("scenes/gallery/figures.json") ? "scenes/gallery"
                                                                                         : detail::findDataDir("scenes/gallery");
                    if (o->sceneDir.empty())
                        throw InputError("no scenes/gallery here or in the installed data (share/shadelab): pass --scenes DIR");
                }
                std::stringstream ss(*only);
                for (std::string n; std::getline(ss, n, ',');)
                    if (!n.empty()) o->only.push_back(n);
                o->progress = [](int done, int total, const std::string& file, const std::string& title) {
                    if (file.empty()) std::fprintf(stderr, "\r[%d/%d] done%*s\n", done, total, 60, "");
                    else std::fprintf(stderr, "\r[%d/%d] %-14s %-56.56s", done + 1, total, file.c_str(), title.c_str());
                    std::fflush(stderr);
                };
                const GalleryResult r = makeGallery(*o);
                fmt::print("{} files in {}; open {}/index.html\n", r.files.size(), o->outDir, o->outDir);
                return 0;
            }};
}

}  // namespace shadelab::cli
