#pragma once
// Sentences for the synthetic speaker to say, composed from a small built-in grammar of
// statements, questions, lists and emphatic remarks about everyday work and places. The
// combinations give tens of thousands of distinct sentences; what is said does not drive
// the gestures (the audio does), it only has to sound like varied speech.
#include <string>

#include "synthetic/random.h"

namespace vkg::synthetic {

enum class SentenceKind { Statement, Question, List, Emphasis };

// One sentence with its final punctuation, for espeak-ng.
std::string compose_sentence(Random& random);
std::string compose_sentence(Random& random, SentenceKind kind);

}  // namespace vkg::synthetic
