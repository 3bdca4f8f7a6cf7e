// The guarded writer: every file the tool writes (images, reports, statistics, configs) goes
// through OutputFile. It refuses to overwrite an input, writes to a temporary file beside the
// target, and renames it into place on commit(), keeping the target's mode and owner. A temporary
// file that is never committed is removed: by the destructor, or by the SIGINT/SIGTERM handlers.
// Temporary files are named ".otm-tmp-<pid>-<n>-<random>-<start of the target's name>"; one left
// by a killed process (SIGKILL) is removed by the next OutputFile in that folder once that pid is
// no longer running and the file is more than a minute old (README, "Files the tool writes").
#pragma once

#include <memory>
#include <string>
#include <vector>

namespace otm {

class OutputFile {
public:
    // Checks the target at once (its folder exists, it is not a folder, it is none of `inputs`
    // unless `force`), so a command can refuse before it works. `label` ("--report") prefixes
    // the errors that name the target. Throws otm::Error.
    OutputFile(const std::string& target, const std::vector<std::string>& inputs = {}, bool force = false,
               const std::string& label = "");
    ~OutputFile();
    OutputFile(const OutputFile&) = delete;
    OutputFile& operator=(const OutputFile&) = delete;

    const std::string& target() const { return target_; }
    // Where to write: beside the target, within NAME_MAX, with the target's extension where it fits.
    const std::string& temp_path() const { return temp_; }
    // Writes `data` to the temporary file (creating it with 0666 & ~umask). Throws otm::Error.
    void write(const std::string& data);
    // Renames the temporary file into place (keeping an existing target's mode and owner).
    void commit();
    // Removes the temporary file (what the destructor does when not committed).
    void discard();
    bool committed() const { return committed_; }
    // "LABEL: TARGET" or "TARGET": how errors name this output
    std::string name() const;

private:
    friend class OutputTransaction;
    void prepare_commit();  // copies the target's mode and owner onto the temporary file
    std::string target_;    // where the file goes (a symlink's own target, resolved)
    std::string shown_;     // the path as the user gave it
    std::string label_;
    std::string temp_;
    int slot_ = -1;         // in the signal handlers' registry
    bool committed_ = false;
};

// Several outputs of one command (image, --report, ...): all are committed, or none. A target
// that existed is kept (hard-linked aside) until every rename has succeeded, and put back if
// one fails. Two outputs of one transaction may not be the same file.
class OutputTransaction {
public:
    OutputFile& add(const std::string& target, const std::vector<std::string>& inputs = {}, bool force = false,
                    const std::string& label = "");
    void commit();

private:
    std::vector<std::unique_ptr<OutputFile>> files_;
};

// Writes `data` to `target` through an OutputFile (refusing `inputs`). Throws otm::Error.
void write_file_guarded(const std::string& target, const std::string& data, const std::vector<std::string>& inputs = {},
                        const std::string& label = "");

// Removes our stale temporary files in `dir` (see above); returns how many. Called by OutputFile.
int remove_stale_temp_files(const std::string& dir);

// The temporary-name prefix, ".otm-tmp-"
extern const char* const kTempPrefix;

}  // namespace otm
