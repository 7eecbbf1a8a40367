// Output paths, checked before the work starts and written aside until everything is done
// (issue 19, rows 1, 6, 10, 11, 12, 20): an output is a regular file or nothing yet (never a
// FIFO, device, symbolic link or directory), never one of the command's inputs, in a directory
// that exists and takes new files; output directories are built beside their place and moved
// in by commit(); SIGINT/SIGTERM/SIGHUP remove whatever is still temporary.
#pragma once
#include <string>
#include <vector>

namespace fab {

// Blocks SIGINT, SIGTERM and SIGHUP in the calling thread and every thread it starts later, and
// starts one thread that waits for them: it removes the registered temporary paths and then ends
// the process by the same signal. Call first in main(), before any other thread exists.
void install_signal_cleanup();
// A temporary file or directory (removed whole) to delete if the process is interrupted.
void register_temp(const std::string& path);
void unregister_temp(const std::string& path);

// InputError(path, ...) unless `path` can be written as a regular file (see above). `inputs` are
// the files the command reads (compared by identity, so ./a.stl and a.stl are the same file).
void check_output_file(const std::string& path, const std::vector<std::string>& inputs = {});

// The outputs of one command run. file()/dir() check a path at once and return where to write
// it meanwhile (beside it: same file system); commit() renames everything into place; whatever
// was not committed is removed by the destructor (or by the signal thread).
class Outputs {
  public:
    explicit Outputs(std::vector<std::string> inputs = {});
    ~Outputs();
    Outputs(const Outputs&) = delete;
    Outputs& operator=(const Outputs&) = delete;

    std::string file(const std::string& path);
    // A directory (created with its missing parents at commit); an existing one is merged into:
    // files of the same name are replaced one by one, other files stay.
    std::string dir(const std::string& path);
    void commit();

  private:
    struct Staged {
        std::string target, temp;
        bool is_dir;
    };
    std::vector<std::string> inputs_;
    std::vector<Staged> staged_;
    bool committed_ = false;
};

}  // namespace fab
