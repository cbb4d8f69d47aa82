// What the project's reader makes of one (possibly corrupted) file, judged: an error must
// name the file; an accepted file must hold values a real drive could produce.
#pragma once

#include <string>

#include "tests/mutation/corpus.h"

namespace whiteout::mutation {

enum class Outcome {
  kRejected,         // an error that names the file: good
  kAccepted,         // read, and every value plausible: good
  kUnnamedError,     // an error that does not say which file: bad
  kAcceptedGarbage,  // read with exit-0 values no drive produces: bad
};

struct Verdict {
  Outcome outcome;
  std::string detail;  // the error message or what is implausible
};

Verdict ReadAndJudge(const CorpusFile& file);

}  // namespace whiteout::mutation
