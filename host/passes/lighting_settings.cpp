#include "passes/lighting_settings.hpp"

#include "clshade_shared.h"
#include "common/error.hpp"

namespace clshade {

namespace {

template <class Enum, size_t N>
Enum parse(const std::string& name, const char* what, const std::pair<const char*, Enum> (&table)[N]) {
    std::string known;
    for (const auto& [text, value] : table) {
        if (name == text) return value;
        known += known.empty() ? text : std::string(", ") + text;
    }
    throw InputError("unknown " + std::string(what) + " '" + name + "' (known: " + known + ")");
}

template <class Enum, size_t N>
std::string name_of(Enum value, const std::pair<const char*, Enum> (&table)[N]) {
    for (const auto& [text, v] : table)
        if (v == value) return text;
    return "?";
}

const std::pair<const char*, LightingModel> models[] = {
    {"lambert", LightingModel::Lambert}, {"phong", LightingModel::Phong}, {"blinn-phong", LightingModel::BlinnPhong}};
const std::pair<const char*, Normalization> normalizations[] = {{"classic", Normalization::Classic},
                                                               {"physical", Normalization::Physical}};
const std::pair<const char*, Shading> shadings[] = {{"fragment", Shading::Fragment}, {"vertex", Shading::Vertex}};
const std::pair<const char*, PowerForm> powers[] = {
    {"exp-log1p", PowerForm::Exp1p}, {"powr", PowerForm::Powr}, {"pow", PowerForm::Pow}, {"exp2-log2", PowerForm::Exp2Log2},
    {"polynomial", PowerForm::Polynomial}};
const std::pair<const char*, TexelStorage> texel_storages[] = {
    {"auto", TexelStorage::Auto}, {"buffer", TexelStorage::Buffer}, {"image", TexelStorage::Image}};

}  // namespace

LightingModel parse_model(const std::string& name) { return parse(name, "lighting model", models); }
Normalization parse_normalization(const std::string& name) { return parse(name, "normalization", normalizations); }
Shading parse_shading(const std::string& name) { return parse(name, "shading", shadings); }
PowerForm parse_power(const std::string& name) { return parse(name, "power form", powers); }
TexelStorage parse_texel_storage(const std::string& name) {
    return parse(name, "texel storage", texel_storages);
}
std::string to_string(LightingModel model) { return name_of(model, models); }
std::string to_string(Normalization normalization) { return name_of(normalization, normalizations); }
std::string to_string(Shading shading) { return name_of(shading, shadings); }
std::string to_string(PowerForm power) { return name_of(power, powers); }
std::string to_string(TexelStorage storage) {
    return name_of(storage, texel_storages);
}

BuildConfig lighting_build_config(const FeatureSet& f, const LightingSettings& s) {
    BuildConfig config;
    config.accuracy = s.accuracy;
    const int64_t model = s.model == LightingModel::Lambert ? CLS_MODEL_LAMBERT
                          : s.model == LightingModel::Phong ? CLS_MODEL_PHONG
                                                            : CLS_MODEL_BLINN_PHONG;
    const int64_t power = s.power == PowerForm::Powr ? CLS_POW_POWR
                          : s.power == PowerForm::Pow ? CLS_POW_POW
                          : s.power == PowerForm::Exp2Log2 ? CLS_POW_EXP2_LOG2
                          : s.power == PowerForm::Polynomial ? CLS_POW_POLYNOMIAL
                                                      : CLS_POW_EXP_LOG1P;
    const bool all = !s.specialize;
    config.defines = {
        {"CLS_MODEL", model},
        {"CLS_PHYSICAL", s.normalization == Normalization::Physical},
        {"CLS_POW_FORM", power},
        {"CLS_HAS_DIRECTIONAL", all || f.directional_lights > 0},
        {"CLS_HAS_POINT", all || f.point_lights > 0},
        {"CLS_HAS_SPOT", all || f.spot_lights > 0},
        {"CLS_HAS_SPECULAR", (all || f.specular) && s.model != LightingModel::Lambert},
        {"CLS_HAS_AMBIENT", all || f.ambient},
        {"CLS_HAS_EMISSION", all || f.emission},
        {"CLS_HAS_TEXTURES", builds_textures(f, s)},
        {"CLS_HAS_ALPHA_MASK", all || f.alpha_mask},  // traced rays pass where texture alpha cuts out
        {"CLS_HAS_DOUBLE_SIDED", builds_double_sided(f, s)},
        {"CLS_SHADOWS", s.shadows},
        {"CLS_BVH_WIDE", 1},  // shadow rays walk the 8-wide BVH (upload_scene uploads it)
        {"CLS_FALLOFF_NONE", s.falloff == Falloff::None},
        {"CLS_CULL_LIGHTS", s.cull_lights && (all || f.ranged_lights > 0)},
        {"CLS_GROUP_PAIRS", s.pair_groups},
    };
    return config;
}

bool builds_double_sided(const FeatureSet& f, const LightingSettings& s) {
    return !s.specialize || f.double_sided;
}
bool builds_textures(const FeatureSet& f, const LightingSettings& s) {
    return !s.specialize || f.textures;
}

}  // namespace clshade
