// ocio-tonemap: Command make-config.
#include "cli/cli.h"

namespace otm::cli {

int make_merged_config(const std::string& dir, const std::string& base, bool rename)
{
    MergeOptions o;
    o.rename = rename;
    const MergedConfig m = write_merged_config(dir, base, o);
    std::printf("%s: wrote %s/config.ocio\n", m.config->getName(), dir.c_str());
    info(merge_summary(m));
    return 0;
}

int cmd_make_config(int argc, char** argv)
{
    Args a(argc, argv, 2, kMakeConfigOwn, "make-config");
    if (a.positional.size() != 1)
        throw UsageError("make-config: expected one output folder");
    if (a.flag("--rename") && !a.has("--base"))
        throw UsageError("--rename: only with --base");
    if (auto base = a.str("--base"))
        return make_merged_config(a.positional[0], *base, a.flag("--rename"));
    write_config(a.positional[0]);
    std::printf("%s: wrote %s/config.ocio\n", config_name().c_str(), a.positional[0].c_str());
    return 0;
}

}  // namespace otm::cli
