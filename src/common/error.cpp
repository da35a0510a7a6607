#include "common/error.h"

namespace inkplay {

int exit_code(ErrorKind kind)
{
    switch (kind) {
    case ErrorKind::usage: return 64;
    case ErrorKind::config: return 78;
    case ErrorKind::input_missing: return 66;
    case ErrorKind::input_corrupt: return 65;
    case ErrorKind::output: return 73;
    case ErrorKind::numerical: return 70;
    case ErrorKind::interrupted: return 143;  // main() uses 128 + the signal received
    case ErrorKind::internal: return 70;
    }
    return 70;
}

}  // namespace inkplay
