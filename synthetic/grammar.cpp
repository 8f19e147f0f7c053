#include "synthetic/grammar.h"

#include <array>
#include <span>
#include <string>

namespace vkg::synthetic {
namespace {

// Word lists of this project's own choosing; every slot combines with every other.
constexpr std::array kSubjects = {"my neighbour",     "the whole team",       "our old teacher",
                                  "a friend of mine", "the new manager",      "my little sister",
                                  "everyone here",    "the baker downstairs", "the bus driver",
                                  "nobody in town",   "the committee",        "my grandfather"};
constexpr std::array kVerbs = {"fixed", "painted", "forgot", "planned", "found",   "described",
                               "built", "moved",   "sold",   "cleaned", "counted", "carried"};
constexpr std::array kObjects = {"the garden fence",  "a wooden boat",     "the kitchen table",
                                 "the winter market", "an old bicycle",    "the library roof",
                                 "a small harbour",   "the morning train", "the village map",
                                 "a box of letters",  "the red lantern",   "the tallest ladder"};
constexpr std::array kWhen = {
    "last week",    "on a rainy Tuesday", "before lunch",  "in the spring",    "after the storm",
    "this morning", "every single year",  "late at night", "without any help", "just in time"};
constexpr std::array kOpeners = {"Honestly,",   "You know,",          "Well,",
                                 "So,",         "Believe it or not,", "As it turns out,",
                                 "In the end,", "Funny enough,"};
constexpr std::array kQuestionStarts = {"Why would", "How could", "When did", "Where did", "Did"};
constexpr std::array kItems = {"apples", "candles", "blankets", "maps",  "hammers",
                               "paint",  "rope",    "lamps",    "bread", "stamps",
                               "boots",  "nails",   "baskets",  "kites"};
constexpr std::array kListFrames = {"We still need", "For the trip we packed",
                                    "At the market they had", "Please bring",
                                    "In the shed I found"};
constexpr std::array kIntensifiers = {"really", "absolutely", "truly", "so", "incredibly"};
constexpr std::array kAdjectives = {"wonderful", "ridiculous", "important", "beautiful",
                                    "strange",   "perfect",    "enormous",  "brilliant"};
constexpr std::array kEmphaticFrames = {"That was", "It is", "This is", "Oh, that is"};

template <size_t N>
std::string pick(Random& r, const std::array<const char*, N>& words) {
  return words[size_t(r.integer(0, int(N) - 1))];
}

std::string statement(Random& r) {
  std::string s = r.chance(0.4) ? pick(r, kOpeners) + " " : "";
  std::string subject = pick(r, kSubjects);
  if (s.empty()) subject[0] = char(std::toupper(subject[0]));
  s += subject + " " + pick(r, kVerbs) + " " + pick(r, kObjects) + " " + pick(r, kWhen);
  if (r.chance(0.3)) s += ", and then " + pick(r, kVerbs) + " " + pick(r, kObjects);
  return s + ".";
}

std::string question(Random& r) {
  // "Did" and the wh-words take the verb's base form: the grammar keeps a plain list of
  // base forms for that.
  static constexpr std::array kBase = {"fix",   "paint", "forget", "plan",  "find",  "describe",
                                       "build", "move",  "sell",   "clean", "count", "carry"};
  return pick(r, kQuestionStarts) + " " + pick(r, kSubjects) + " " + pick(r, kBase) + " " +
         pick(r, kObjects) + " " + pick(r, kWhen) + "?";
}

std::string list(Random& r) {
  const int count = r.integer(3, 5);
  std::string s = pick(r, kListFrames) + " ";
  std::string previous;
  for (int i = 0; i < count; ++i) {
    std::string item = pick(r, kItems);
    if (item == previous) item.insert(0, "more ");
    previous = item;
    if (i > 0) s += i + 1 == count ? ", and " : ", ";
    s += item;
  }
  return s + ".";
}

std::string emphasis(Random& r) {
  return pick(r, kEmphaticFrames) + " " + pick(r, kIntensifiers) + " " + pick(r, kAdjectives) +
         (r.chance(0.5) ? "!" : ", " + pick(r, kIntensifiers) + " " + pick(r, kAdjectives) + "!");
}

}  // namespace

std::string compose_sentence(Random& random, SentenceKind kind) {
  switch (kind) {
    case SentenceKind::Statement:
      return statement(random);
    case SentenceKind::Question:
      return question(random);
    case SentenceKind::List:
      return list(random);
    case SentenceKind::Emphasis:
      return emphasis(random);
  }
  return statement(random);
}

std::string compose_sentence(Random& random) {
  const double u = random.uniform();
  const SentenceKind kind = u < 0.5    ? SentenceKind::Statement
                            : u < 0.7  ? SentenceKind::Question
                            : u < 0.85 ? SentenceKind::List
                                       : SentenceKind::Emphasis;
  return compose_sentence(random, kind);
}

}  // namespace vkg::synthetic
