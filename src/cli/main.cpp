// ocio-tonemap: the global options and the dispatch to one function per command (cli/cli.h).
#include "cli/cli.h"

using namespace otm;
using namespace otm::cli;

int main(int argc, char** argv)
{
    // Global options, before or after the command
    std::vector<char*> args;
    bool version = false, help = false;
    for (int i = 0; i < argc; ++i) {
        const std::string w = argv[i];
        if (i > 0 && (w == "-q" || w == "--quiet"))
            g_verbosity = 0;
        else if (i > 0 && (w == "-v" || w == "--verbose"))
            g_verbosity = 2;
        else if (i > 0 && w == "--progress")
            g_progress_forced = true;
        else if (i > 0 && w == "--version")
            version = true;
        else if (i > 1 && (w == "-h" || w == "--help"))
            help = true;
        else
            args.push_back(argv[i]);
    }
    for (int i = 0; i < argc; ++i)
        g_command_line += (i ? " " : "") + std::string(argv[i]);
    argc = int(args.size());
    argv = args.data();
    if (version) {
        std::fputs(version_text().c_str(), stdout);
        return 0;
    }
    if (argc < 2) {
        // The commands only; every option is one command away
        std::fputs((std::string(kCommands) + "\none command's options: ocio-tonemap COMMAND --help; every option: "
                                             "ocio-tonemap help\n").c_str(),
                   stderr);
        return 2;
    }
    const std::string cmd = argv[1];
    if (cmd == "help" || cmd == "--help" || cmd == "-h") {
        if (argc > 2) {
            const std::string u = command_usage(argv[2]);
            if (u.empty()) {
                std::fprintf(stderr, "ocio-tonemap: help: unknown command '%s'; see 'ocio-tonemap help'\n", argv[2]);
                return 2;
            }
            std::fputs(u.c_str(), stdout);
            return 0;
        }
        std::fputs(usage().c_str(), stdout);
        return 0;
    }
    if (help) {
        const std::string u = command_usage(cmd);
        if (!u.empty()) {
            std::fputs(u.c_str(), stdout);
            return 0;
        }
    }
    g_progress = std::make_unique<Progress>(progress_enabled());
    try {
        if (cmd == "analyze")
            return cmd_analyze(argc, argv);
        if (cmd == "apply")
            return cmd_apply(argc, argv);
        if (cmd == "bloom")
            return cmd_bloom(argc, argv);
        if (cmd == "score")
            return cmd_score(argc, argv);
        if (cmd == "plan")
            return cmd_plan(argc, argv);
        if (cmd == "list")
            return cmd_list(argc, argv);
        if (cmd == "scenes")
            return cmd_scenes(argc, argv);
        if (cmd == "demo")
            return cmd_demo(argc, argv);
        if (cmd == "make-config")
            return cmd_make_config(argc, argv);
        std::fprintf(stderr, "ocio-tonemap: unknown command '%s'; see 'ocio-tonemap help'\n", cmd.c_str());
        return 2;
    } catch (const UsageError& e) {
        std::fprintf(stderr, "ocio-tonemap: %s\n", e.what());
        return 2;
    } catch (const Error& e) {
        std::fprintf(stderr, "ocio-tonemap: %s\n", one_line(e.what()).c_str());
        return 1;
    } catch (const OCIO_NAMESPACE::Exception& e) {
        std::fprintf(stderr, "ocio-tonemap: OpenColorIO: %s\n", one_line(e.what()).c_str());
        return 1;
    } catch (const std::bad_alloc&) {
        std::fprintf(stderr, "ocio-tonemap: %s: out of memory; try a smaller image or --size, or free memory\n",
                     cmd.c_str());
        return 1;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "ocio-tonemap: %s\n", one_line(e.what()).c_str());
        return 1;
    }
}
