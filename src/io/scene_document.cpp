#include <shadelab/scene_document.h>

#include <shadelab/model.h>

#include <shadelab/png.h>

#include <cerrno>
#include <cstdio>
#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <variant>

#include <fmt/format.h>

#include <shadelab/error.h>

#include <shadelab/i18n_format.h>

namespace shadelab {

namespace fs = std::filesystem;
using Json = SceneDocument::Json;

std::vector<std::string> splitKeyPath(const std::string& path) {
    std::vector<std::string> keys;
    std::stringstream ss(path);
    for (std::string k; std::getline(ss, k, '.');) keys.push_back(k);
    return keys;
}

std::vector<std::string> splitWords(const std::string& text) {
    std::istringstream in(text);
    std::vector<std::string> words;
    for (std::string w; in >> w;) words.push_back(w);
    return words;
}

std::vector<std::vector<SceneOverride>> sweepOverrides(const SceneDocument& doc, const std::vector<std::string>& words) {
    if (words.empty()) return {};
    const std::string& key = words.front();
    const bool shininess = key == "shininess", attenuation = key == "attenuation";
    if (!shininess && !attenuation && key.find('.') == std::string::npos) return {};
    if (words.size() < 2) throw InputError(trf("split {}: expected one value a pane after it, e.g. split shininess 2 20 200", key));
    std::vector<std::string> paths;
    if (shininess) {
        if (const SceneDocument::Json* m = doc.at("materials"); m && m->is_object())
            for (const auto& [name, value] : m->items()) paths.push_back("materials." + name + ".shininess");
        if (const SceneDocument::Json* objects = doc.at("objects"); objects && objects->is_array())
            for (std::size_t i = 0; i < objects->size(); ++i)
                if ((*objects)[i].contains("material") && (*objects)[i]["material"].is_object())
                    paths.push_back("objects." + std::to_string(i) + ".material.shininess");
        if (paths.empty()) throw InputError(tr("split shininess: the scene has no material of its own to set it in (materials, or an object's material)"));
    } else if (attenuation) {
        const Scene& s = doc.scene();
        for (std::size_t i = 0; i < s.lights.size(); ++i)
            if (!std::holds_alternative<DirectionalLight>(s.lights[i])) paths.push_back("lights." + std::to_string(i) + ".attenuation");
        if (paths.empty()) throw InputError(tr("split attenuation: the scene has no point, spot or area light (a directional light is not attenuated)"));
    } else {
        paths.push_back(key);
    }
    std::vector<std::vector<SceneOverride>> panes;
    for (std::size_t v = 1; v < words.size(); ++v) {
        std::string value = words[v];
        if (value.find(',') != std::string::npos && value.front() != '[') value = "[" + value + "]";  // 1,0.2,0 → [1,0.2,0]
        std::vector<SceneOverride>& sets = panes.emplace_back();
        for (const std::string& path : paths) sets.push_back({path, value});
    }
    return panes;
}

// Two-space indentation with arrays of numbers on one line, as scene files are written by hand:
// "eye": [0, 0.6, 7], not one number a line.
static void writePretty(const Json& j, std::string& out, int indent) {
    const std::string pad(static_cast<std::size_t>(indent), ' ');
    if (j.is_object() && !j.empty()) {
        out += "{\n";
        std::size_t i = 0;
        for (auto it = j.begin(); it != j.end(); ++it, ++i) {
            out += pad + "  " + Json(it.key()).dump() + ": ";
            writePretty(it.value(), out, indent + 2);
            out += i + 1 < j.size() ? ",\n" : "\n";
        }
        out += pad + "}";
    } else if (j.is_array() && !j.empty() && std::any_of(j.begin(), j.end(), [](const Json& e) { return e.is_structured(); })) {
        out += "[\n";
        for (std::size_t i = 0; i < j.size(); ++i) {
            out += pad + "  ";
            writePretty(j[i], out, indent + 2);
            out += i + 1 < j.size() ? ",\n" : "\n";
        }
        out += pad + "]";
    } else if (j.is_array()) {
        out += "[";
        for (std::size_t i = 0; i < j.size(); ++i) out += (i ? ", " : "") + j[i].dump();
        out += "]";
    } else {
        out += j.dump();
    }
}

static std::string pretty(const Json& j) {
    std::string out;
    writePretty(j, out, 0);
    return out + "\n";
}

void SceneDocument::open(const std::string& text, const std::string& name, const std::string& baseDir, ShapeCache* filled) {
    ShapeCache cache;
    if (filled) cache = std::move(*filled);
    Scene scene = parseScene(text, name, baseDir, {}, &cache);  // throws: nothing changes
    Json doc;
    try {
        doc = Json::parse(text);
    } catch (const Json::exception& e) {
        throw InputError(fmt::format("{}: {}", name, e.what()));  // parseScene read it, so this does not happen
    }
    doc_ = std::move(doc);
    changes_ = SceneChanges{true, true, true, true, true, true, true, true};
    name_ = name;
    baseDir_ = baseDir;
    scene_ = std::move(scene);
    cache_ = std::move(cache);
    modified_ = false;
    ++version_;
    ++shapeVersion_;
}

void SceneDocument::openFile(const std::string& path) {
    if (fs::is_directory(path)) throw InputError(trf("{}: is a folder, not a scene file", path));
    if (isModelFile(path)) {  // a model as a scene, saved beside it as STEM.json (never over the model)
        ShapeCache cache;
        ModelScene ms = modelScene(path, &cache);
        const fs::path p(path);
        fs::path json = p;
        json.replace_extension(".json");
        open(ms.text, json.string(), p.has_parent_path() ? p.parent_path().string() : ".", &cache);
        scene_.notes.insert(scene_.notes.begin(), ms.notes.begin(), ms.notes.end());
        modified_ = true;  // not yet saved anywhere
        return;
    }
    std::ifstream in(path, std::ios::binary);
    if (!in) throw InputError(trf("{}: cannot open the scene file: {}", path, systemError(errno)));
    std::stringstream ss;
    ss << in.rdbuf();
    const fs::path p(path);
    open(ss.str(), path, p.has_parent_path() ? p.parent_path().string() : ".");
}

void SceneDocument::reread(Json candidate) {
    const std::size_t misses = cache_.misses;
    Scene scene = parseScene(candidate.dump(2), name_, baseDir_, {}, &cache_);  // throws: nothing changes
    const auto differs = [&](const char* key) {
        const auto a = doc_.find(key), b = candidate.find(key);
        if ((a == doc_.end()) != (b == candidate.end())) return true;
        return a != doc_.end() && *a != *b;
    };
    changes_ = SceneChanges{differs("image"), differs("camera"), differs("render"), differs("ambient"),
                            differs("materials"), differs("lights"), differs("objects"), cache_.misses != misses};
    doc_ = std::move(candidate);
    scene_ = std::move(scene);
    modified_ = true;
    ++version_;
    if (cache_.misses != misses) ++shapeVersion_;
}

void SceneDocument::set(const std::string& path, const Json& value) { set(SceneOverride{path, value.dump()}); }

void SceneDocument::set(const SceneOverride& o) {
    Json candidate = doc_;
    applyOverride(candidate, o, name_);
    if (candidate == doc_) return;
    reread(std::move(candidate));
}

void SceneDocument::erase(const std::string& path) {
    Json candidate = doc_;
    const std::vector<std::string> keys = splitKeyPath(path);
    Json* cur = &candidate;
    for (std::size_t i = 0; i + 1 < keys.size(); ++i) {
        if (cur->is_array()) cur = &cur->at(std::stoul(keys[i]));
        else cur = &cur->at(keys[i]);
    }
    if (cur->is_array()) cur->erase(std::stoul(keys.back()));
    else cur->erase(keys.back());
    reread(std::move(candidate));
}

void SceneDocument::append(const std::string& arrayPath, const Json& value) {
    Json candidate = doc_;
    Json* cur = &candidate;
    for (const std::string& k : splitKeyPath(arrayPath)) cur = cur->is_array() ? &cur->at(std::stoul(k)) : &(*cur)[k];
    if (cur->is_null()) *cur = Json::array();
    cur->push_back(value);
    reread(std::move(candidate));
}

const Json* SceneDocument::at(const std::string& path) const {
    const Json* cur = &doc_;
    for (const std::string& k : splitKeyPath(path)) {
        if (cur->is_array()) {
            char* end = nullptr;
            const unsigned long i = std::strtoul(k.c_str(), &end, 10);
            if (*end || i >= cur->size()) return nullptr;
            cur = &(*cur)[i];
        } else if (cur->is_object()) {
            const auto it = cur->find(k);
            if (it == cur->end()) return nullptr;
            cur = &*it;
        } else {
            return nullptr;
        }
    }
    return cur;
}

std::string SceneDocument::text(std::optional<std::pair<int, int>> size) const {
    Json out = doc_;
    if (size) {
        out["image"]["width"] = size->first;
        out["image"]["height"] = size->second;
    }
    return pretty(out);
}

void SceneDocument::save(const std::string& path, std::optional<std::pair<int, int>> size) {
    Json out = doc_;
    if (size) {
        out["image"]["width"] = size->first;
        out["image"]["height"] = size->second;
    }
    // Mesh files are named relative to the scene file: relative to the new one's folder now.
    const fs::path target = fs::absolute(path);
    if (auto it = out.find("objects"); it != out.end() && it->is_array())
        for (Json& o : *it)
            if (o.is_object() && o.value("shape", "") == "mesh" && o.contains("file") && o["file"].is_string()) {
                const fs::path f(o["file"].get<std::string>());
                if (f.is_relative())
                    o["file"] = fs::relative(fs::absolute(fs::path(baseDir_) / f), target.parent_path()).generic_string();
            }
    writeFileAtomic(target.string(), pretty(out));
    doc_ = std::move(out);  // the saved file is the document now (its mesh paths, its size)
    baseDir_ = target.parent_path().string();
    name_ = path;
    modified_ = false;
}

void SceneDocument::readWith(const std::vector<SceneOverride>& extra, Scene& out, ShapeCache& cache) const {
    if (extra.empty()) {
        out = scene_;
        return;
    }
    out = parseScene(doc_.dump(), name_, baseDir_, extra, &cache);
}

}  // namespace shadelab
