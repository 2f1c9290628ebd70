#include "csg/text/resolver.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <set>
#include <unordered_set>

#include "csg/error.hpp"
#include "csg/text/tokenize.hpp"

namespace csg::text {

const char* to_string(MatchKind k) noexcept {
  switch (k) {
    case MatchKind::category: return "category";
    case MatchKind::alias: return "alias";
    case MatchKind::wordnet: return "wordnet";
    case MatchKind::head_noun: return "head_noun";
    case MatchKind::embedding: return "embedding";
    case MatchKind::llm: return "llm";
    case MatchKind::unknown: break;
  }
  return "unknown";
}

bool parse_match_kind(std::string_view s, MatchKind& out) noexcept {
  for (MatchKind k : {MatchKind::category, MatchKind::alias, MatchKind::wordnet, MatchKind::head_noun,
           MatchKind::embedding, MatchKind::llm, MatchKind::unknown})
    if (s == to_string(k)) {
      out = k;
      return true;
    }
  return false;
}

const char* to_string(CategoryRelation r) noexcept {
  switch (r) {
    case CategoryRelation::same: return "same";
    case CategoryRelation::kind_of: return "kind_of";
    case CategoryRelation::near: return "near";
    case CategoryRelation::none: break;
  }
  return "none";
}

bool parse_relation(std::string_view s, CategoryRelation& out) noexcept {
  for (CategoryRelation r :
      {CategoryRelation::same, CategoryRelation::kind_of, CategoryRelation::near, CategoryRelation::none})
    if (s == to_string(r)) {
      out = r;
      return true;
    }
  return false;
}

namespace {

// Things a home holds, by WordNet lexicographer file (lexnames(5WN)): animals, artefacts,
// documents and labels (noun.communication), food, natural objects, plants, money and cards
// (noun.possession), substances. The other files are acts, attributes, feelings, times, ...,
// which no household category is.
bool is_thing(const Synset& s) {
  switch (s.lex_filenum) {
    case 5:
    case 6:
    case 10:
    case 13:
    case 17:
    case 20:
    case 21:
    case 27: return true;
    default: return false;
  }
}
// Household categories are artefacts, food and plants first of all.
bool in_domain(const Synset& s) { return s.lex_filenum == 6 || s.lex_filenum == 13 || s.lex_filenum == 20; }

// Words that say nothing about what a thing is, left out of the gloss-overlap tie-break.
bool is_stopword(const std::string& w) {
  static const std::unordered_set<std::string> s = {
      "a",
      "an",
      "the",
      "of",
      "for",
      "in",
      "on",
      "to",
      "and",
      "or",
      "with",
      "by",
      "at",
      "is",
      "it",
      "its",
      "as",
      "from",
      "that",
      "which",
      "used",
      "use",
      "usually",
      "often",
      "some",
      "such",
      "other",
      "one",
      "into",
      "be",
      "are",
      "can",
      "also",
      "next",
      "near",
      "room",
      "rooms",
      "small",
      "large",
      "their",
      "them",
      "who",
      "what",
      "where",
      "when",
      "this",
      "these",
      "those",
      "has",
      "have",
      "any",
      "each",
      "something",
  };
  return s.count(w) > 0;
}

// Lower-case content words, crudely singular ("dishes" and "dish" meet).
std::vector<std::string> content_words(std::string_view text) {
  std::vector<std::string> out;
  for (std::string w : tokenize(text)) {
    if (w.size() < 3 || is_stopword(w)) continue;
    if (w.size() > 4 && w.ends_with("es") && !w.ends_with("ses"))
      w.resize(w.size() - 2);
    else if (w.size() > 3 && w.ends_with('s') && !w.ends_with("ss"))
      w.pop_back();
    out.push_back(std::move(w));
  }
  return out;
}

std::size_t overlap(const std::unordered_set<std::string>& a, const std::vector<std::string>& b) {
  std::set<std::string> seen;
  for (const auto& w : b)
    if (a.count(w)) seen.insert(w);
  return seen.size();
}

std::string sentence(std::string s) {
  if (s.empty()) return s;
  s[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(s[0])));
  if (s.back() != '.') s += '.';
  return s;
}

std::string join(const std::vector<std::string>& w, std::size_t b, std::size_t e) {
  std::string s;
  for (std::size_t i = b; i < e; ++i) s += (i > b ? " " : "") + w[i];
  return s;
}

bool eligible(const CategoryKnowledge& c, ResolveRole role) {
  const CategoryRole r = c.effective_role();
  if (role == ResolveRole::movable) return r != CategoryRole::stationary;
  if (role == ResolveRole::stationary) return r != CategoryRole::movable;
  return true;
}

}  // namespace

struct Resolver::Match {
  MatchKind kind = MatchKind::unknown;
  CategoryRelation relation = CategoryRelation::none;
  const CategoryKnowledge* entry = nullptr;
  std::string matched;
  double confidence = 0;
  std::string sense, category_sense, gloss;
  bool not_a_thing = false;  // WordNet knows the phrase, and none of its senses is a physical thing
  bool doubtful = false;     // a category the role rules out was nearer
};

struct Resolver::Index {
  struct Sense {
    std::uint32_t offset = 0;
    std::vector<std::vector<std::uint32_t>> paths;
  };
  struct Category {
    std::vector<Sense> senses;
    std::unordered_set<std::string> context;  // content words of its names and texts
  };
  std::vector<Category> categories;  // in knowledge-base order
  struct Name {
    std::size_t category = 0;
    Eigen::VectorXf encoding;
  };
  std::vector<Name> names;  // every key and alias with a known word, for step 4
};

Resolver::Resolver(const KnowledgeBase& kb, const SentenceEncoder* encoder, std::shared_ptr<const WordNet> wordnet,
    ResolverOptions options)
    : kb_(&kb), encoder_(encoder), wordnet_(std::move(wordnet)), opts_(options) {
  if (!opts_.use_wordnet) wordnet_.reset();
  if (!opts_.use_embedding) encoder_ = nullptr;
}

Resolver::~Resolver() = default;

// Built on first use: a run that only meets known names (training, csg-eval on iTHOR) never
// pays for reading a thousand synsets. Without WordNet and word vectors it is empty.
const Resolver::Index& Resolver::index() const {
  std::call_once(once_, [this] {
    auto ix = std::make_unique<Index>();
    const auto& cats = kb_->categories();
    ix->categories.resize(cats.size());
    for (std::size_t i = 0; i < cats.size(); ++i) {
      const CategoryKnowledge& c = cats[i];
      Index::Category& ic = ix->categories[i];
      if (wordnet_) {
        std::vector<std::string> ctx = content_words(c.key + " " + c.location + " " + c.usage);
        for (const auto& a : c.aliases)
          for (auto& w : content_words(a)) ctx.push_back(std::move(w));
        ic.context.insert(ctx.begin(), ctx.end());
        std::vector<std::uint32_t> chosen;
        if (c.wordnet) {
          for (std::size_t k = 0; k < c.wordnet->size(); ++k) {
            const auto o = wordnet_->find_sense((*c.wordnet)[k]);
            if (!o)
              throw Error(ErrorCode::invalid, kb_->source(),
                  "categories." + c.key + ".wordnet[" + std::to_string(k) + "]",
                  "\"" + (*c.wordnet)[k] + "\" is not a noun sense of the WordNet database in " +
                      wordnet_->directory());
            chosen.push_back(*o);
          }
        } else {
          // Per name, its physical sense whose synonyms and definition share the most words with
          // the category's names and texts (a simplified Lesk); ties go to the more frequent sense.
          // Household categories are artefacts, food and plants; a name's senses in those domains
          // are preferred to its other physical senses ("mouse" the device over the rodent).
          std::vector<std::string> names{c.key};
          names.insert(names.end(), c.aliases.begin(), c.aliases.end());
          for (const auto& n : names) {
            std::optional<std::uint32_t> best;
            std::size_t best_overlap = 0;
            bool best_domain = false;
            for (std::uint32_t o : wordnet_->senses(n)) {
              const Synset s = wordnet_->synset(o);
              if (!is_thing(s)) continue;
              const bool domain = in_domain(s);
              std::vector<std::string> sig = content_words(s.definition());
              for (const auto& w : s.words)
                for (auto& x : content_words(w)) sig.push_back(std::move(x));
              const std::size_t ov = overlap(ic.context, sig);
              if (!best || (domain && !best_domain) || (domain == best_domain && ov > best_overlap)) {
                best = o;
                best_overlap = ov;
                best_domain = domain;
              }
            }
            if (best && std::find(chosen.begin(), chosen.end(), *best) == chosen.end()) chosen.push_back(*best);
          }
        }
        for (std::uint32_t o : chosen) ic.senses.push_back({o, wordnet_->hypernym_paths(o)});
      }
      if (encoder_) {
        std::vector<std::string> names{c.key};
        names.insert(names.end(), c.aliases.begin(), c.aliases.end());
        for (const auto& n : names) {
          Encoding e = encoder_->encode_ex(n);
          if (e.known > 0) ix->names.push_back({i, std::move(e.vector)});
        }
      }
    }
    index_ = std::move(ix);
  });
  return *index_;
}

std::vector<std::string> Resolver::category_senses(const CategoryKnowledge& c) const {
  std::vector<std::string> out;
  if (!wordnet_) return out;
  const Index& ix = index();
  const auto& cats = kb_->categories();
  for (std::size_t i = 0; i < cats.size(); ++i)
    if (cats[i].key == c.key)
      for (const auto& s : ix.categories[i].senses) out.push_back(wordnet_->sense_name(s.offset));
  return out;
}

std::optional<Resolver::Match> Resolver::exact(const std::string& name) const {
  std::vector<std::string> forms{name};
  // Regular plurals of the last word first; WordNet adds the irregular ones ("knives").
  const std::size_t sp = name.rfind(' ');
  const std::string head = name.substr(sp == std::string::npos ? 0 : sp + 1);
  const std::string stem = name.substr(0, name.size() - head.size());
  if (head.size() > 3 && head.ends_with("ies")) forms.push_back(stem + head.substr(0, head.size() - 3) + "y");
  if (head.size() > 3 && head.ends_with("es")) forms.push_back(stem + head.substr(0, head.size() - 2));
  if (head.size() > 2 && head.ends_with('s') && !head.ends_with("ss"))
    forms.push_back(stem + head.substr(0, head.size() - 1));
  if (wordnet_)
    for (const auto& l : wordnet_->lemmas(name)) forms.push_back(normalize_name(l));
  for (const auto& f : forms) {
    if (const CategoryKnowledge* c = kb_->find_category(f)) {
      Match m;
      m.kind = f == c->key ? MatchKind::category : MatchKind::alias;
      m.relation = CategoryRelation::same;
      m.entry = c;
      m.matched = name;
      m.confidence = 1;
      return m;
    }
  }
  return std::nullopt;
}

std::optional<Resolver::Match> Resolver::by_wordnet(const std::string& phrase, ResolveRole role) const {
  if (!wordnet_) return std::nullopt;
  const std::vector<std::uint32_t> senses = wordnet_->senses(phrase);
  if (senses.empty()) return std::nullopt;
  const Index& ix = index();
  const auto& cats = kb_->categories();
  struct Best {
    double score = -1, wup = 0;
    std::size_t overlap = 0, rank = 0, category = 0, category_sense = 0;
    std::uint32_t offset = 0;
    CategoryRelation relation = CategoryRelation::near;
  };
  std::vector<Synset> synsets;
  bool any_thing = false, any_domain = false;
  for (std::uint32_t o : senses) {
    synsets.push_back(wordnet_->synset(o));
    any_thing = any_thing || is_thing(synsets.back());
    any_domain = any_domain || in_domain(synsets.back());
  }
  // A compound's own head word is evidence too: "salad bowl" is a bowl if WordNet agrees it is
  // near one, even where it files it under plates.
  const CategoryKnowledge* head = nullptr;
  if (const std::size_t sp = phrase.rfind(' '); sp != std::string::npos)
    if (auto h = exact(phrase.substr(sp + 1))) head = h->entry;
  std::optional<Best> best;
  for (std::size_t rank = 0; rank < senses.size(); ++rank) {
    const Synset& synset = synsets[rank];
    // Where the name has a household sense (artefact, food, plant), its other senses are not
    // what a robot is asked for ("cabbage" the vegetable, not the slang for money).
    if (!is_thing(synset) || (any_domain && !in_domain(synset))) continue;
    const auto paths = wordnet_->hypernym_paths(senses[rank]);
    std::optional<std::vector<std::string>> signature;  // read only when a tie needs it
    std::optional<Best> here;                           // this sense's best category
    std::size_t tied = 0;                               // categories sharing here's similarity
    constexpr double kTie = 1e-9;
    for (std::size_t c = 0; c < cats.size(); ++c) {
      if (!eligible(cats[c], role)) continue;
      const auto& cs = ix.categories[c].senses;
      double w = 0;
      std::size_t which = 0;
      CategoryRelation rel = CategoryRelation::near;
      for (std::size_t k = 0; k < cs.size(); ++k) {
        const double x = wu_palmer(paths, cs[k].paths);
        // The category's sense on a hypernym path of the name's: the thing is that category, or
        // a kind of it ("duct tape" is an adhesive tape), not merely near it.
        CategoryRelation r = CategoryRelation::near;
        if (cs[k].offset == senses[rank])
          r = CategoryRelation::same;
        else
          for (const auto& path : paths)
            if (std::find(path.begin(), path.end(), cs[k].offset) != path.end()) r = CategoryRelation::kind_of;
        if (x > w || (x == w && r != CategoryRelation::near && rel == CategoryRelation::near)) {
          w = x;
          which = k;
          rel = r;
        }
      }
      if (w < opts_.wordnet_threshold) continue;
      const double score = w - opts_.sense_penalty * static_cast<double>(rank) +
                           (&cats[c] == head ? opts_.head_bonus : 0.0) +
                           (rel != CategoryRelation::near ? opts_.kind_of_bonus : 0.0);
      if (here && score < here->score - kTie) continue;
      if (!signature) {
        signature = content_words(synset.definition());
        for (const auto& word : synset.words)
          for (auto& x : content_words(word)) signature->push_back(std::move(x));
      }
      const std::size_t ov = overlap(ix.categories[c].context, *signature);
      if (here && score <= here->score + kTie) {
        ++tied;
        // Same similarity: the category whose texts share more words with the gloss; else the first.
        if (ov <= here->overlap) continue;
      } else {
        tied = 1;
      }
      here = Best{score, w, ov, rank, c, which, senses[rank], rel};
    }
    // Three or more categories equally near mean the common ancestor is too general to tell
    // them apart (everything under "device" is 0.875 from "tongs"): no evidence either way.
    if (!here || (tied >= 3 && here->overlap == 0)) continue;
    if (!best || here->score > best->score + kTie) best = here;
  }
  Match m;
  m.matched = phrase;
  if (!best) {
    if (!any_thing) {
      m.not_a_thing = true;
      m.sense = wordnet_->sense_name(senses.front());
      m.gloss = wordnet_->synset(senses.front()).definition();
      return m;
    }
    return std::nullopt;
  }
  m.kind = MatchKind::wordnet;
  m.relation = best->relation;
  m.entry = &cats[best->category];
  m.confidence = best->wup;
  m.sense = wordnet_->sense_name(best->offset);
  m.category_sense = wordnet_->sense_name(ix.categories[best->category].senses[best->category_sense].offset);
  m.gloss = wordnet_->synset(best->offset).definition();
  return m;
}

std::optional<Resolver::Match> Resolver::by_head(const std::vector<std::string>& words, ResolveRole role) const {
  auto as_head = [&](Match m) {
    m.kind = MatchKind::head_noun;
    m.confidence *= opts_.head_noun_factor;
    // "bottom cabinet" is a cabinet, "bag of chips" a bag; a head only near a category stays near.
    if (m.relation == CategoryRelation::same) m.relation = CategoryRelation::kind_of;
    return m;
  };
  // "chest of drawers" is a name (step 1); "bag of chips" and "mug with a chip" are about their
  // first noun phrase.
  // A head matched by its name still has to suit the role: a "tea light" is no ceiling light.
  auto named = [&](const std::string& phrase) -> std::optional<Match> {
    auto m = exact(phrase);
    if (m && !eligible(*m->entry, role)) return std::nullopt;
    return m;
  };
  static const std::array<const char*, 6> links = {"of", "for", "with", "without", "from", "containing"};
  for (std::size_t p = 1; p + 1 < words.size(); ++p) {
    if (std::find_if(links.begin(), links.end(), [&](const char* l) { return words[p] == l; }) == links.end()) continue;
    const std::vector<std::string> left(words.begin(), words.begin() + static_cast<std::ptrdiff_t>(p));
    const std::string phrase = join(left, 0, left.size());
    if (auto m = named(phrase)) return as_head(*m);
    if (auto m = by_wordnet(phrase, role);
        m && !m->not_a_thing && (left.size() > 1 || m->confidence >= opts_.head_wordnet_threshold))
      return as_head(*m);
    if (left.size() > 1)
      if (auto m = by_head(left, role)) return m;
    break;
  }
  // English compounds put the head last: "bottom cabinet", "tomato soup can".
  for (std::size_t k = 1; k < words.size(); ++k) {
    const std::string suffix = join(words, k, words.size());
    if (auto m = named(suffix)) {
      Match h = as_head(*m);
      // The head is only a short alias of a more specific category ("dispenser" of "soap
      // dispenser"): a "snack dispenser" is near that category, not a kind of it.
      if (m->kind == MatchKind::alias && tokenize(m->entry->key).size() > words.size() - k &&
          !m->entry->key.starts_with(join(words, 0, k)))
        h.relation = CategoryRelation::near;
      return h;
    }
    // A WordNet collocation ("pressure cooker") is specific; a lone last word is ambiguous
    // ("light" of "tea light") and has to be nearer a category to count.
    const bool one_word = k + 1 == words.size();
    if (auto m = by_wordnet(suffix, role);
        m && !m->not_a_thing && (!one_word || m->confidence >= opts_.head_wordnet_threshold))
      return as_head(*m);
  }
  return std::nullopt;
}

std::optional<Resolver::Match> Resolver::by_embedding(const std::string& phrase, ResolveRole role) const {
  if (!encoder_) return std::nullopt;
  const Encoding q = encoder_->encode_ex(phrase);
  if (q.known == 0) return std::nullopt;
  const Index& ix = index();
  const auto& cats = kb_->categories();
  float best = -2, best_any = -2;
  const Index::Name* hit = nullptr;
  for (const auto& n : ix.names) {
    const float s = cosine(q.vector, n.encoding);
    best_any = std::max(best_any, s);
    if (!eligible(cats[n.category], role)) continue;
    if (s > best) {  // strict: the first name in knowledge-base order wins ties
      best = s;
      hit = &n;
    }
  }
  if (!hit || static_cast<double>(best) < opts_.embedding_min) return std::nullopt;
  Match m;
  m.kind = MatchKind::embedding;
  m.relation = CategoryRelation::near;
  m.entry = &cats[hit->category];
  m.matched = phrase;
  m.confidence = std::max(0.0, static_cast<double>(best));
  // "bottom cabinet" as a movable target: the cabinet it names is ruled out, and whatever movable
  // name is nearest after it is a guess, to be reported as one.
  m.doubtful = best_any > best;
  return m;
}

Resolution Resolver::resolve(std::string_view name, ResolveRole role) const {
  Resolution r;
  r.name = normalize_name(name);
  r.category = r.name;
  if (r.name.empty()) {
    finish(r);
    return r;
  }
  std::optional<Match> m = exact(r.name);
  std::string gloss;  // what WordNet says the whole name is, even when no category is near
  if (!m) {
    if (auto w = by_wordnet(r.name, role)) {
      if (w->not_a_thing) {
        r.sense = w->sense;
        r.gloss = w->gloss;
        finish(r);
        return r;
      }
      m = std::move(w);
    } else if (wordnet_) {
      for (std::uint32_t o : wordnet_->senses(r.name))
        if (const Synset s = wordnet_->synset(o); is_thing(s)) {
          gloss = s.definition();
          break;
        }
    }
  }
  bool doubtful = false;
  const std::vector<std::string> words = tokenize(r.name);
  if (!m && words.size() > 1) m = by_head(words, role);
  if (!m) m = by_embedding(r.name, role);
  if (m) {
    r.kind = m->kind;
    r.relation = m->relation;
    r.entry = m->entry;
    r.category = m->relation == CategoryRelation::near ? r.name : m->entry->key;
    r.matched = m->matched;
    r.confidence = m->confidence;
    r.sense = m->sense;
    r.category_sense = m->category_sense;
    r.gloss = m->gloss.empty() ? gloss : m->gloss;
    doubtful = m->doubtful;
  } else {
    r.gloss = gloss;
  }
  finish(r);
  r.low_confidence = r.low_confidence || doubtful;
  return r;
}

namespace {

// A list of the knowledge base as weighted names: the first 1, the k-th 1 / k, times `scale`.
std::vector<WeightedName> weighted(const std::vector<std::string>& names, float scale, const KnowledgeBase* kb) {
  std::vector<WeightedName> out;
  for (std::size_t k = 0; k < names.size(); ++k) {
    std::string n = kb ? kb->resolve(names[k]).value_or(names[k]) : names[k];
    out.push_back({std::move(n), scale / static_cast<float>(k + 1)});
  }
  return out;
}

}  // namespace

void Resolver::finish(Resolution& r) const {
  r.low_confidence = r.confidence < opts_.low_confidence;
  r.described = r.entry != nullptr || !r.gloss.empty() || (encoder_ && encoder_->encode_ex(r.name).known > 0);
  if (!r.entry) {
    // Nothing near: the name itself, and what WordNet says it is when it knows.
    r.location = r.name;
    r.usage = r.gloss.empty() ? r.name : sentence(r.gloss);
    return;
  }
  // The lists: the entry's own, else those of the nearest broader category that has them ("a
  // bath sheet is a towel").
  const CategoryKnowledge* lists = r.entry;
  for (const std::string& up : kb_->kinds_of(r.entry->key)) {
    if (!lists->rooms.empty() || !lists->receptacles.empty()) break;
    lists = kb_->find_category(up);
  }
  // A near category lends its lists at the strength of the match; one that stands in gives them whole.
  const float scale =
      r.relation == CategoryRelation::near ? static_cast<float>(std::clamp(r.confidence, 0.0, 1.0)) : 1.0f;
  r.rooms = weighted(lists->rooms, scale, nullptr);
  r.receptacles = weighted(lists->receptacles, scale, kb_);
  r.location = r.entry->location;
  const bool named = r.kind == MatchKind::category || r.kind == MatchKind::alias;
  if (r.relation == CategoryRelation::near) {
    // Another thing: its own name and definition first, what it is a kind of, then what the
    // nearest category lends (docs/knowledge-format.md, "The target's own commonsense").
    std::string own = r.gloss.empty() ? sentence(r.name) : sentence(r.gloss);
    if (wordnet_ && !r.sense.empty())
      if (const auto o = wordnet_->find_sense(r.sense))
        for (const WordNetPointer& p : wordnet_->synset(*o).pointers)
          if (p.symbol == "@" || p.symbol == "@i") {
            std::string up = wordnet_->synset(p.offset).words.front();
            std::replace(up.begin(), up.end(), '_', ' ');
            own += " A kind of " + up + ".";
            break;
          }
    r.usage = own + " " + r.entry->usage;
    return;
  }
  r.usage = (named || r.gloss.empty()) ? r.entry->usage : sentence(r.gloss) + " " + r.entry->usage;
}

}  // namespace csg::text
