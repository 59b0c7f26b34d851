// `lumis COMMAND ...`: the command-line front end of the SDK (docs/cli.md).
#include "command.hpp"

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>

int main(int argc, char** argv)
{
    // Past a file-size limit (ulimit -f) the kernel would kill the process mid-write; ignored,
    // the write fails with EFBIG and the command reports the file and exits 1, the old file kept.
    std::signal(SIGXFSZ, SIG_IGN);
    const int code = lumis::cli::runCommandLine(argc, argv);
    // Results on stdout are output too: a full disk or a closed pipe is an error, not success.
    if (std::fflush(stdout) != 0 || std::ferror(stdout)) {
        std::fprintf(stderr, "lumis %s: cannot write the results to standard output: %s\n", argc > 1 ? argv[1] : "",
                     std::strerror(errno));
        return code == 0 ? 1 : code;
    }
    return code;
}
