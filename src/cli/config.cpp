// ocio-tonemap: The config for --engine ocio and --look: where it comes from, recognising a look in it.
#include "cli/cli.h"

namespace otm::cli {

// The config's looks work in Linear Rec.709
void to_rec709(Image& img) { convert_primaries(img, rec709_chromaticities()); }

// analyze --look: what apply --engine ocio --look sets, and the statistics it came from
nlohmann::ordered_json look_json(const Args& a, const Options& o, Image img)
{
    const LoadedConfig cfg = load_config(a);
    const LookDef look = recognise(cfg, *a.str("--look"));
    to_rec709(img);
    if (!look.adaptive())
        return look_measurement_json(look, {}, 0.0);
    // The value to set on the look's dynamic property: the look's exposure minus its grade's
    // (refused beyond what a float chain applies, as apply --engine ocio refuses it)
    const plugin::Adaptation ad = plugin::measure(img, look, o.params.nits_per_unit);
    plugin::check_applicable(ad, look.name);
    return look_measurement_json(look, ad, grade_in_effect(cfg.config, look.name).exposure);
}

// PREFIX/share/ocio-tonemap/ocio, so a moved install keeps working); else the source tree's
std::string default_config()
{
    if (const char* env = std::getenv("OCIO"); env && *env)
        return env;
    std::error_code ec;
    const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
    if (!ec) {
        const fs::path installed = exe.parent_path().parent_path() / "share" / "ocio-tonemap" / "ocio" / "config.ocio";
        if (fs::is_regular_file(installed, ec))
            return installed.string();
    }
    return std::string(OTM_SOURCE_DIR) + "/ocio/config.ocio";
}

LoadedConfig load_config(const Args& a)
{
    LoadedConfig c;
    c.path = a.str("--config").value_or(default_config());
    // Errors name where the config came from: --config, $OCIO, or the bundled one
    const char* env = std::getenv("OCIO");
    c.source = a.has("--config") ? "--config" : (env && *env ? "$OCIO" : "bundled config");
    c.config = load_config_file(c.path, c.source);
    return c;
}

LookDef recognise(const LoadedConfig& c, const std::string& look)
{
    try {
        return recognise_look(c.config, look);
    } catch (const Error& e) {
        const std::string m = e.what();
        if (m.rfind("--config: ", 0) == 0)  // about the config: name its file
            throw Error(c.source + ": " + c.path + ":"
                        + m.substr(std::min(m.size(), 10 + std::strlen(c.config->getName()))));
        if (m.rfind("--look: ", 0) == 0)  // a name the config does not have: a command-line mistake (exit 2)
            throw UsageError(m);
        throw;
    }
}

// The one input file and -o OUT of apply and bloom
std::pair<std::string, std::string> input_and_output(const Args& a, const std::string& cmd)
{
    if (a.positional.size() != 1)
        throw UsageError(cmd + ": expected one input file, got " + std::to_string(a.positional.size()));
    auto out = a.str("-o");
    if (!out)
        throw UsageError(cmd + ": -o OUT is required");
    return { a.positional[0], *out };
}

}  // namespace otm::cli
