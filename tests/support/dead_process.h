#pragma once

namespace whiteout::testing {

// The id of a process that has exited and been reaped: what a killed writer leaves in the
// names of its staging folders.
long DeadProcessId();

}  // namespace whiteout::testing
