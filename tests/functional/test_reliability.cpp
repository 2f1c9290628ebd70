// What the tools promise about outputs and hostile inputs (docs/reliability.md): outputs never
// replace devices, FIFOs or symbolic links; a failed run leaves the previous output intact; a
// full stdout is an I/O failure; output names never collide silently; options out of range are
// usage errors; a batch goes on past an input that runs out of memory; LLM clients are per thread;
// ids cannot drive the terminal and control characters never reach an SVG.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <chrono>
#include <fstream>
#include <set>
#include <thread>

#include "csg/io/json.hpp"
#include "csg_test.hpp"
// Last: <resolv.h> defines _res, which Eigen's headers use as a name.
#include "../unit/llm/fake_llm_server.hpp"

namespace {

using namespace csg::test;
using csg::io::json;

const fs::path kScene = source_dir() / "data/scenes/apartment.json";

std::string cmd(const std::string& t, const std::string& args) { return quote(tool(t).string()) + " " + args; }

std::string scene_with_id(const std::string& id_json) {
  return R"({"header": {"format": "csg-scene", "version": 1}, "scene": {"id": )" + id_json + R"(},
  "objects": [
    {"id": "t", "category": "DiningTable", "role": "stationary", "box": {"center": [0, 0, 0.4], "size": [1, 1, 0.8]}},
    {"id": "c", "category": "Chair", "role": "stationary", "box": {"center": [0.8, 0, 0.45], "size": [0.4, 0.4, 0.9]}},
    {"id": "m", "category": "Mug", "role": "movable", "parent": "t", "relation": "on",
     "box": {"center": [0, 0, 0.85], "size": [0.1, 0.1, 0.1]}}]})";
}

bool is_link(const fs::path& p) {
  std::error_code ec;
  return fs::is_symlink(fs::symlink_status(p, ec));
}

// ---- 1: outputs never replace what is not a regular file --------------------------------------

TEST(Reliability, OutputToDevNullStaysADevice) {
  const RunResult r = run(cmd("csg-localize", quote(kScene.string()) + " -t mug -q -o /dev/null"));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(fs::is_character_file("/dev/null"));
  EXPECT_EQ(r.out, "");  // the output went to /dev/null, not stdout
}

TEST(Reliability, OutputToDevFullIsAnIoError) {
  const RunResult r = run(cmd("csg-localize", quote(kScene.string()) + " -t mug -q -o /dev/full"));
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_NE(r.err.find("/dev/full"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("write failed"), std::string::npos) << r.err;
  EXPECT_TRUE(fs::is_character_file("/dev/full"));
}

TEST(Reliability, OutputToAFifoIsStreamedAndTheFifoStays) {
  TempDir tmp;
  const fs::path fifo = tmp / "out.json", got = tmp / "got.json";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  std::thread reader([&] { (void)run("cat " + quote(fifo.string()) + " > " + quote(got.string())); });
  const RunResult r = run(cmd("csg-localize", quote(kScene.string()) + " -t mug -q -o " + quote(fifo.string())));
  reader.join();
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(fs::is_fifo(fifo));
  const json j = csg::io::parse_json(read_text(got), got.string());
  EXPECT_EQ(j["format"], "csg-localization");
}

TEST(Reliability, OutputThroughASymlinkWritesItsTargetAndKeepsTheLink) {
  TempDir tmp;
  const fs::path real = tmp / "real.json", link = tmp / "link.json", link2 = tmp / "link2.json";
  write_text(real, "old\n");
  fs::create_symlink("real.json", link);
  fs::create_symlink("link.json", link2);  // a chain of two links
  const RunResult r = run(cmd("csg-localize", quote(kScene.string()) + " -t mug -q -o " + quote(link2.string())));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(is_link(link));
  EXPECT_TRUE(is_link(link2));
  EXPECT_EQ(csg::io::parse_json(read_text(real), real.string())["format"], "csg-localization");
  // A dangling link: the file it names is created, the link stays.
  const fs::path dangling = tmp / "dangling.json";
  fs::create_symlink("made.json", dangling);
  const RunResult d = run(cmd("csg-localize", quote(kScene.string()) + " -t mug -q -o " + quote(dangling.string())));
  ASSERT_EQ(d.exit_code, 0) << d.err;
  EXPECT_TRUE(is_link(dangling));
  EXPECT_TRUE(fs::is_regular_file(tmp / "made.json"));
}

TEST(Reliability, OutputDashIsStdout) {
  const RunResult r = run(cmd("csg-localize", quote(kScene.string()) + " -t mug -q -o -"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(csg::io::parse_json(r.out, "stdout")["format"], "csg-localization");
  EXPECT_FALSE(fs::exists("-"));
}

// ---- 7: a failed run leaves the previous output intact ----------------------------------------

TEST(Reliability, FailedLocalizeKeepsThePreviousOutput) {
  TempDir tmp;
  const fs::path out = tmp / "loc.json", bad = tmp / "bad.json";
  write_text(out, "previous good output\n");
  write_text(bad, "{ truncated");
  const RunResult r = run(cmd("csg-localize", quote(bad.string()) + " -t mug -q -o " + quote(out.string())));
  EXPECT_EQ(r.exit_code, 4) << r.err;
  EXPECT_EQ(read_text(out), "previous good output\n");
  const RunResult u = run(cmd("csg-localize", quote(kScene.string()) + " -t zorblax -q -o " + quote(out.string())));
  EXPECT_EQ(u.exit_code, 5) << u.err;
  EXPECT_EQ(read_text(out), "previous good output\n");
  // A batch with one good input still writes (the good part), as documented.
  const RunResult b = run(
      cmd("csg-localize", quote(bad.string()) + " " + quote(kScene.string()) + " -t mug -q -o " + quote(out.string())));
  EXPECT_EQ(b.exit_code, 1) << b.err;
  EXPECT_EQ(csg::io::parse_json(read_text(out), out.string())["format"], "csg-localization");
}

TEST(Reliability, FailedSearchKeepsThePreviousOutAndSummary) {
  TempDir tmp;
  const fs::path out = tmp / "ep.jsonl", sum = tmp / "sum.md", bad = tmp / "bad.json";
  write_text(out, "old episodes\n");
  write_text(sum, "old summary\n");
  write_text(bad, "{ truncated");
  const RunResult r = run(cmd("csg-search", quote(bad.string()) + " --policies frontier --quiet --out " +
                                                quote(out.string()) + " --summary " + quote(sum.string())));
  EXPECT_EQ(r.exit_code, 4) << r.err;
  EXPECT_EQ(read_text(out), "old episodes\n");
  EXPECT_EQ(read_text(sum), "old summary\n");
}

// ---- 8: a full stdout is an I/O failure -------------------------------------------------------

// csg-eval and csg-train print to stdout through the same run_tool exit path (--help shows it).
TEST(Reliability, EveryToolFailsWhenStdoutIsFull) {
  const std::string scene = quote(kScene.string());
  const fs::path vectors = source_dir() / "data/vectors/glove-wink-100d-q8.csgv";
  for (const std::string& c : {cmd("csg-build", scene), cmd("csg-localize", scene + " -t mug -q"),
           cmd("csg-vectors", "info " + quote(vectors.string())), cmd("csg-knowledge", "check " + scene),
           cmd("csg-search", scene + " --policies frontier --episodes-per-scene 1 --quiet"),
           cmd("csg-build", "--version"), cmd("csg-eval", "--help"), cmd("csg-train", "--help")}) {
    SCOPED_TRACE(c);
    const RunResult r = run(c + " > /dev/full");
    EXPECT_EQ(r.exit_code, 3) << r.err;
    EXPECT_NE(r.err.find("stdout"), std::string::npos) << r.err;
  }
}

// ---- 6 and 10: output names never collide silently; an output is never an input ---------------

TEST(Reliability, CollidingOutputNamesAreReportedAndTheFirstInInputOrderWins) {
  std::set<std::string> contents;
  for (const char* threads : {"1", "2"}) {
    TempDir tmp;
    fs::create_directories(tmp / "in");
    write_text(tmp / "in/a.json", scene_with_id(R"("room/1")"));
    write_text(tmp / "in/b.json", scene_with_id(R"("room_1")"));
    write_text(tmp / "in/c.json", scene_with_id(R"("room?1")"));
    write_text(tmp / "in/d.json", scene_with_id(R"("room/1")"));  // the same id as a.json
    const RunResult r = run(cmd("csg-build", quote((tmp / "in").string()) + " -o " + quote((tmp / "out").string()) +
                                                 " --summary none --threads " + threads));
    SCOPED_TRACE(threads);
    EXPECT_EQ(r.exit_code, 1) << r.err;
    EXPECT_NE(r.err.find("output name collision"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("b.json: scene 'room_1'"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("c.json: scene 'room?1'"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("d.json: scene 'room/1'"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("(the same scene id)"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("3 outputs not written"), std::string::npos) << r.err;
    std::size_t files = 0;
    for (const auto& e : fs::directory_iterator(tmp / "out")) files += e.is_regular_file();
    EXPECT_EQ(files, 1u);
    const std::string kept = read_text(tmp / "out/room_1.json");
    EXPECT_NE(kept.find("\"room/1\""), std::string::npos);  // a.json, the first in input order
    contents.insert(kept);
  }
  EXPECT_EQ(contents.size(), 1u);  // the same survivor for any --threads
}

TEST(Reliability, BuildNeverOverwritesItsInput) {
  TempDir tmp;
  const fs::path in = tmp / "x.json";
  const std::string scene = scene_with_id(R"("x")");
  write_text(in, scene);
  const RunResult r = run(cmd("csg-build", quote(in.string()) + " -o " + quote(in.string())));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("overwrite the input"), std::string::npos) << r.err;
  EXPECT_EQ(read_text(in), scene);
  // A folder as its own output: the scene's output file is the input itself.
  const RunResult f = run(cmd("csg-build", quote(tmp.path().string()) + " -o " + quote(tmp.path().string())));
  EXPECT_EQ(f.exit_code, 5) << f.err;
  EXPECT_NE(f.err.find("is an input of this run"), std::string::npos) << f.err;
  EXPECT_EQ(read_text(in), scene);
  const RunResult g = run(cmd("csg-build",
      quote(in.string()) + " -o " + quote((tmp / "o.json").string()) + " --graph " + quote((tmp / "o.json").string())));
  EXPECT_EQ(g.exit_code, 2) << g.err;
  EXPECT_NE(g.err.find("the same path"), std::string::npos) << g.err;
  EXPECT_FALSE(fs::exists(tmp / "o.json"));
}

// Every tool, every output option: an output that is one of the run's inputs — by name, through a
// symbolic link or as a hard link (the same device and inode) — is a usage error and the input
// stays byte for byte; so are two outputs naming one file.
TEST(Reliability, NoToolWritesAnOutputOntoOneOfItsInputs) {
  TempDir tmp;
  const fs::path x = tmp / "x.json", sym = tmp / "sym.json", hard = tmp / "hard.json";
  const std::string scene = read_text(kScene);
  write_text(x, scene);
  fs::create_symlink("x.json", sym);
  fs::create_hard_link(x, hard);
  const std::string X = quote(x.string());
  const std::string search = X + " --policies frontier --episodes-per-scene 1 --quiet ";
  const fs::path model = source_dir() / "data/models/csg-tl.csgm";
  const fs::path kb = tmp / "kb.json";
  fs::copy_file(source_dir() / "data/knowledge/categories.json", kb);
  const std::string kb_text = read_text(kb);
  std::vector<std::pair<std::string, std::string>> cases;  // tool, arguments with @ for the output
  for (const char* opt : {"--out", "--summary", "--summary-json", "--svg"})
    cases.push_back({"csg-search", search + opt + " @"});
  for (const char* opt : {"-o", "--svg"}) cases.push_back({"csg-localize", X + " -t mug -q " + opt + " @"});
  cases.push_back({"csg-build", X + " -o @"});
  cases.push_back({"csg-build", X + " --graph @"});
  cases.push_back({"csg-eval", "links --test " + X + " --model " + quote(model.string()) + " --json @"});
  cases.push_back({"csg-train", X + " -o " + quote((tmp / "m.csgm").string()) + " --log @ --epochs 1"});
  for (const fs::path& out : {x, sym, hard})
    for (const auto& [t, args] : cases) {
      std::string a = args;
      a.replace(a.find('@'), 1, quote(out.string()));
      SCOPED_TRACE(t + " " + a);
      const RunResult r = run(cmd(t, a));
      EXPECT_EQ(r.exit_code, 2) << r.err;
      EXPECT_NE(r.err.find("would overwrite the input"), std::string::npos) << r.err;
      EXPECT_EQ(read_text(x), scene);
      EXPECT_TRUE(is_link(sym));
    }
  // Another input than the scene: the model, a knowledge file; and csg-search --summarize.
  EXPECT_EQ(run(cmd("csg-localize", X + " -t mug -q --knowledge " + quote(kb.string()) + " " +
                                        quote((source_dir() / "data/knowledge/pairs.json").string()) + " -o " +
                                        quote(kb.string())))
                .exit_code,
      2);
  EXPECT_EQ(read_text(kb), kb_text);
  const fs::path eps = tmp / "eps.jsonl";
  ASSERT_EQ(run(cmd("csg-search", search + "--out " + quote(eps.string()))).exit_code, 0);
  const std::string episodes = read_text(eps);
  const RunResult sum =
      run(cmd("csg-search", "--summarize " + quote(eps.string()) + " --summary " + quote(eps.string())));
  EXPECT_EQ(sum.exit_code, 2) << sum.err;
  EXPECT_EQ(read_text(eps), episodes);
  const RunResult twice = run(cmd("csg-search", "--summarize " + quote(eps.string()) + " " + quote(eps.string())));
  EXPECT_EQ(twice.exit_code, 2) << twice.err;
  EXPECT_NE(twice.err.find("is given twice"), std::string::npos) << twice.err;
  // csg-vectors convert: --output onto an --include list.
  const fs::path words = tmp / "words.txt";
  write_text(words, "mug\n");
  const RunResult v = run(cmd("csg-vectors", "convert --input " + quote((tmp / "none.tgz").string()) + " --include " +
                                                 quote(words.string()) + " --output " + quote(words.string())));
  EXPECT_EQ(v.exit_code, 2) << v.err;
  EXPECT_EQ(read_text(words), "mug\n");
  // Two outputs on one file (also through a link).
  const fs::path o = tmp / "o.jsonl", olink = tmp / "olink.jsonl";
  fs::create_symlink("o.jsonl", olink);
  const RunResult two =
      run(cmd("csg-search", search + "--out " + quote(o.string()) + " --summary " + quote(olink.string())));
  EXPECT_EQ(two.exit_code, 2) << two.err;
  EXPECT_NE(two.err.find("is also the output of --out"), std::string::npos) << two.err;
  EXPECT_FALSE(fs::exists(o));
  // -o f.JSON is a file, whatever the letter case of its extension (not a folder).
  const RunResult upper = run(cmd("csg-build", X + " -o " + quote((tmp / "f.JSON").string()) + " --summary none"));
  EXPECT_EQ(upper.exit_code, 0) << upper.err;
  EXPECT_TRUE(fs::is_regular_file(tmp / "f.JSON"));
}

// A file of many bad lines: the first 100 messages and a count, not one message per line held
// until the end (5 M bad lines in 15 KB of gzip took 1.45 GB); every line is still counted.
TEST(Reliability, ManyBadLinesKeepTheFirstMessagesAndACount) {
  TempDir tmp;
  std::string text = json::parse(read_text(source_dir() / "tests/data/bad/localize/unknown-target.json")).dump() + "\n";
  for (int i = 0; i < 300; ++i) text += "{\n";
  write_text(tmp / "bad.jsonl", text);
  for (const char* t : {"csg-build", "csg-search"}) {
    SCOPED_TRACE(t);
    const std::string extra =
        std::string(t) == "csg-search" ? " --policies frontier --episodes-per-scene 1 --quiet" : "";
    const RunResult r = run(cmd(t, quote((tmp / "bad.jsonl").string()) + extra));
    EXPECT_EQ(r.exit_code, 1) << r.err;
    std::size_t errors = 0;
    for (std::size_t at = r.err.find("error: "); at != std::string::npos; at = r.err.find("error: ", at + 1)) ++errors;
    EXPECT_EQ(errors, 101u) << r.err.substr(0, 500);  // 100 messages and the count of the rest
    EXPECT_NE(
        r.err.find("... and 200 more failed lines of the same input (the first 100 are listed)"), std::string::npos);
    EXPECT_NE(r.err.find("300 of 301 inputs failed"), std::string::npos) << r.err.substr(r.err.size() - 300);
  }
}

// --knowledge C C, or one category in two files, silently overrode in csg-localize while
// csg-knowledge refused it: every tool refuses it now (the bundle merges with MergePolicy::error).
TEST(Reliability, ACategoryInTwoKnowledgeFilesIsRefusedByEveryTool) {
  TempDir tmp;
  const std::string cats = quote((source_dir() / "data/knowledge/categories.json").string());
  const std::string pairs = quote((source_dir() / "data/knowledge/pairs.json").string());
  write_text(tmp / "extra.json",
      R"({"format": "csg-knowledge", "version": 1, "categories": {"mug": {"role": "movable", )"
      R"("location": "On the moon.", "usage": "Holding moon dust."}}})");
  const std::string extra = quote((tmp / "extra.json").string());
  for (const std::string& kb : {cats + " " + cats + " " + pairs, cats + " " + pairs + " " + extra}) {
    SCOPED_TRACE(kb);
    const RunResult r = run(cmd("csg-localize", quote(kScene.string()) + " -t mug -q --knowledge " + kb));
    EXPECT_EQ(r.exit_code, 5) << r.err;
    EXPECT_NE(r.err.find("duplicate category"), std::string::npos) << r.err;
    const RunResult k = run(cmd("csg-knowledge", "check " + quote(kScene.string()) + " --knowledge " + kb));
    EXPECT_EQ(k.exit_code, 5) << k.err;
  }
}

// --svg with several localizations draws the first one and says so.
TEST(Reliability, SvgOfSeveralLocalizationsSaysWhichItDrew) {
  TempDir tmp;
  const RunResult r =
      run(cmd("csg-localize", quote(kScene.string()) + " " + quote(kScene.string()) +
                                  " -t mug -t book -q -o /dev/null --svg " + quote((tmp / "a.svg").string())));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(fs::is_regular_file(tmp / "a.svg"));
  EXPECT_NE(r.err.find("draws the first localization only"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("3 others were not drawn"), std::string::npos) << r.err;
}

// Sharded csg-build runs writing one folder: scenes whose ids give one file name (room/1, room_1,
// room?1) in different shards each wrote it and exited 0; now every shard claims every scene's
// names in input order, the first keeps the file and the others' shards exit 1.
TEST(Reliability, CollidingOutputNamesAcrossShardsAreReported) {
  TempDir tmp;
  const json base = json::parse(scene_with_id(R"("x")"));
  std::string lines;
  for (const char* id : {"room/1", "room_1", "room?1"}) {
    json s = base;
    s["scene"]["id"] = id;
    lines += s.dump() + "\n";
  }
  write_text(tmp / "three.jsonl", lines);
  std::vector<int> codes;
  for (const char* k : {"1/3", "2/3", "3/3"})
    codes.push_back(
        run(cmd("csg-build", quote((tmp / "three.jsonl").string()) + " -o " + quote((tmp / "out").string()) +
                                 " --summary none --threads 2 --shard " + k))
            .exit_code);
  EXPECT_EQ(codes, (std::vector<int>{0, 1, 1}));
  std::size_t files = 0;
  for (const auto& e : fs::directory_iterator(tmp / "out")) files += e.is_regular_file();
  EXPECT_EQ(files, 1u);
  EXPECT_NE(read_text(tmp / "out/room_1.json").find("\"room/1\""), std::string::npos);
}

// Misleading errors of csg-localize: a target that is not UTF-8 is exit 4 (docs/tools.md: "not UTF-8"),
// not 5; --robot with trailing junk is a usage error; a .jsonl whose first line is {} is scene
// lines (its other houses are localized), not a job list of which nothing runs.
TEST(Reliability, LocalizeTargetsRobotAndJobListsAreReadAsDocumented) {
  TempDir tmp;
  RunResult r = run(cmd("csg-localize", quote(kScene.string()) + " -q -t \"$(printf 'mu\\377g')\""));
  EXPECT_EQ(r.exit_code, 4) << r.err;
  EXPECT_NE(r.err.find("--target"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("not valid UTF-8 at byte 2"), std::string::npos) << r.err;
  for (const char* robot : {"1,2junk", "1,,2", "1", "1,2,3", "nan,1", ",1", "1e999,0"}) {
    r = run(cmd("csg-localize", quote(kScene.string()) + " -q -t mug --robot '" + robot + "'"));
    EXPECT_EQ(r.exit_code, 2) << robot << ": " << r.err;
    EXPECT_NE(r.err.find("--robot"), std::string::npos) << r.err;
  }
  r = run(cmd("csg-localize", quote(kScene.string()) + " -q -t mug --robot ' 1.5 , 1.0 '"));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  const std::string line = json::parse(scene_with_id(R"("house")")).dump();
  write_text(tmp / "houses.jsonl", "{}\n" + line + "\n" + line + "\n");
  r = run(cmd("csg-localize", quote((tmp / "houses.jsonl").string()) + " -q -t mug"));
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("1 of 3 inputs failed"), std::string::npos) << r.err;
  std::size_t records = 0;
  for (const char c : r.out) records += c == '\n';
  EXPECT_EQ(records, 2u) << r.out;
  // An empty list, or one of blank lines, is an error, not a run of nothing.
  write_text(tmp / "blank.jsonl", "\n\n");
  r = run(cmd("csg-localize", quote((tmp / "blank.jsonl").string()) + " -q -t mug"));
  EXPECT_EQ(r.exit_code, 4) << r.err;
}

// SIGKILLed runs leave their hidden temporary outputs: the next write into the folder removes
// those of dead processes of this user (untouched for a minute), and only those.
TEST(Reliability, StaleTemporaryOutputsOfKilledRunsAreCleaned) {
  TempDir tmp;
  // A process id that is gone: a child that has exited.
  const RunResult child = run("sh -c 'echo $$'");
  const std::string dead = child.out.substr(0, child.out.find('\n'));
  const fs::path stale = tmp / (".loc.json.tmp." + dead + ".0"), fresh = tmp / (".loc.json.tmp." + dead + ".1"),
                 alive = tmp / (".loc.json.tmp.1.0"), other = tmp / ".notes.tmp.txt";
  for (const fs::path& p : {stale, fresh, alive, other}) write_text(p, "partial");
  for (const fs::path& p : {stale, alive, other})
    fs::last_write_time(p, fs::file_time_type::clock::now() - std::chrono::minutes(10));
  const RunResult r =
      run(cmd("csg-localize", quote(kScene.string()) + " -t mug -q -o " + quote((tmp / "loc.json").string())));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_FALSE(fs::exists(stale));
  EXPECT_TRUE(fs::exists(fresh));  // written in the last minute: perhaps a run elsewhere
  EXPECT_TRUE(fs::exists(alive));  // pid 1 is alive
  EXPECT_TRUE(fs::exists(other));  // not one of ours
}

TEST(Reliability, AFifoInAnInputFolderIsSkippedNotWaitedFor) {
  TempDir tmp;
  write_text(tmp / "good.json", scene_with_id(R"("good")"));
  ASSERT_EQ(::mkfifo((tmp / "hang.json").c_str(), 0600), 0);
  const RunResult r = run("timeout 60 " + cmd("csg-build", quote(tmp.path().string()) + " --log-level warn"));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("good: rooms"), std::string::npos) << r.out;
  EXPECT_NE(r.err.find("hang.json: not a regular file"), std::string::npos) << r.err;
}

// ---- 4: out of memory fails one input, the batch goes on ---------------------------------------

TEST(Reliability, AnInputThatRunsOutOfMemoryFailsAloneWithTheLimitsCode) {
#if defined(CSG_SANITIZED)
  GTEST_SKIP() << "a sanitizer maps terabytes of shadow memory at start, which ulimit -v forbids; "
                  "the Release build runs this test";
#endif
  TempDir tmp;
  write_text(tmp / "a.json", scene_with_id(R"("a")"));
  write_text(tmp / "c.json", scene_with_id(R"("c")"));
  {
    // 40 MB of JSON: small numbers, each of them a 16-byte tree node and more.
    std::ofstream big(tmp / "b.json");
    big << R"({"header": {"format": "csg-scene", "version": 1}, "objects": [], "extra": [)";
    for (int i = 0; i < 20'000'000; ++i) big << (i ? ",0" : "0");
    big << "]}";
  }
  const RunResult r = run("ulimit -v 900000; " +
                          cmd("csg-build", quote((tmp / "a.json").string()) + " " + quote((tmp / "b.json").string()) +
                                               " " + quote((tmp / "c.json").string())));
  // The tools of a sanitized build cannot start under ulimit -v (their shadow memory), whatever
  // flags this test was compiled with.
  if (r.err.find("ReserveShadowMemoryRange") != std::string::npos) GTEST_SKIP() << "sanitized tools: " << r.err;
  EXPECT_EQ(r.exit_code, 1) << r.err;
  // Refused by the memory estimate before the tree is built, or caught as std::bad_alloc.
  EXPECT_NE(r.err.find("b.json"), std::string::npos) << r.err;
  EXPECT_TRUE(r.err.find("MiB available") != std::string::npos || r.err.find("out of memory") != std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("1 of 3 inputs failed"), std::string::npos) << r.err;
  EXPECT_NE(r.out.find("a: rooms"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("c: rooms"), std::string::npos) << r.out;
  EXPECT_EQ(r.err.find("internal error"), std::string::npos) << r.err;
  const RunResult one = run("ulimit -v 900000; " + cmd("csg-build", quote((tmp / "b.json").string())));
  EXPECT_EQ(one.exit_code, 7) << one.err;
}

// ---- 11: hygiene --------------------------------------------------------------------------------

TEST(Reliability, ControlCharactersInIdsNeverReachTheTerminal) {
  TempDir tmp;
  // An id with an ANSI colour escape and a newline, in a scene with a missing parent.
  std::string s = scene_with_id(R"("evil\u001b[31mred\nfake: line")");
  s.replace(s.find(R"("parent": "t")"), 13, R"("parent": "\u001b[2Jgone")");
  write_text(tmp / "evil.json", s);
  const RunResult r = run(cmd("csg-build", quote((tmp / "evil.json").string())));
  EXPECT_EQ(r.exit_code, 5) << r.err;
  EXPECT_EQ(r.err.find('\x1b'), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("\\x1b[2Jgone"), std::string::npos) << r.err;
  // A good scene with such an id: the summary line escapes it too.
  write_text(tmp / "evil.json", scene_with_id(R"("evil\u001b[31mred\nfake: line")"));
  const RunResult ok = run(cmd("csg-build", quote((tmp / "evil.json").string())));
  ASSERT_EQ(ok.exit_code, 0) << ok.err;
  EXPECT_EQ(ok.out.find('\x1b'), std::string::npos) << ok.out;
  EXPECT_NE(ok.out.find("evil\\x1b[31mred\\x0afake: line: rooms"), std::string::npos) << ok.out;
}

TEST(Reliability, ControlCharactersInACategoryNeverReachTheSvg) {
  TempDir tmp;
  std::string s = read_text(kScene);
  const auto at = s.find("\"category\": \"");
  ASSERT_NE(at, std::string::npos);
  s.insert(at + 13, "\\u0000\\u0001\\u001b");
  write_text(tmp / "scene.json", s);
  const RunResult r = run(cmd(
      "csg-localize", quote((tmp / "scene.json").string()) + " -t mug -q --svg " + quote((tmp / "a.svg").string())));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string svg = read_text(tmp / "a.svg");
  ASSERT_FALSE(svg.empty());
  for (const char c : svg) {
    const auto u = static_cast<unsigned char>(c);
    ASSERT_TRUE(u >= 0x20 || c == '\n' || c == '\t' || c == '\r') << "control character " << int(u) << " in the SVG";
  }
}

TEST(Reliability, SearchFindsItsShippedDataFromAnyFolder) {
  TempDir tmp;
  const fs::path model = source_dir() / "data/models/csg-tl.csgm";
  const RunResult r = run("cd " + quote(tmp.path().string()) + " && " +
                          cmd("csg-search", quote(kScene.string()) + " --policies csg-os --model " +
                                                quote(model.string()) + " --episodes-per-scene 1 --quiet"));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("csg-os SR %"), std::string::npos) << r.out;
}

// ---- 2: one LLM client per thread ------------------------------------------------------------------

#if CSG_WITH_LLM
TEST(Reliability, LlmTargetsWithThreadsUseOneClientPerThread) {
  FakeLlmServer server([](int, const httplib::Request&, httplib::Response& res) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));  // overlap the threads' requests
    res.set_content(chat_body(R"({"category": "mug", "room_hints": ["kitchen"], "location": "on the counter", )"
                              R"("usage": "drinking"})"),
        "application/json");
  });
  TempDir tmp;
  std::string list;
  for (int i = 0; i < 8; ++i)
    list += R"({"scene": ")" + kScene.string() + R"(", "targets": ["the cup I drink from number )" + std::to_string(i) +
            R"("]})" + "\n";
  write_text(tmp / "jobs.jsonl", list);
  const std::string env = "CSG_LLM_BASE_URL=" + server.base_url() + " CSG_LLM_MAX_ATTEMPTS=1 ";
  const RunResult two = run(env + cmd("csg-localize", quote((tmp / "jobs.jsonl").string()) + " --llm -q --threads 2"));
  ASSERT_EQ(two.exit_code, 0) << two.err;
  EXPECT_EQ(server.calls(), 8);
  const RunResult one = run(env + cmd("csg-localize", quote((tmp / "jobs.jsonl").string()) + " --llm -q --threads 1"));
  ASSERT_EQ(one.exit_code, 0) << one.err;
  EXPECT_EQ(two.out, one.out);
  std::size_t lines = 0;
  for (const char c : two.out) lines += c == '\n';
  EXPECT_EQ(lines, 8u);
}

TEST(Reliability, CredentialsInTheLlmUrlAreNeverPrinted) {
  const RunResult r = run("CSG_LLM_BASE_URL=http://alice:s3cret@127.0.0.1:1 CSG_LLM_MAX_ATTEMPTS=1 " +
                          cmd("csg-localize", quote(kScene.string()) + " -t 'the cup I drink from' --llm -q"));
  EXPECT_EQ(r.exit_code, 9) << r.err;
  EXPECT_EQ(r.err.find("s3cret"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("alice"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("http://***@127.0.0.1:1"), std::string::npos) << r.err;
}
#endif  // CSG_WITH_LLM

}  // namespace

namespace {

// csg-localize, csg-search and csg-knowledge check told the user to "give --scannet-labels" and
// two of them had no such option; all three read ScanNet scans with it, also with a label map in
// the v1 shape (rows without NYU ids).
TEST(Reliability, EveryScanReadingToolTakesScannetLabels) {
  const fs::path scan = source_dir() / "tests/data/scannet/scene0999_00";
  for (const char* labels : {"scannetv2-labels.fixture.tsv", "scannet-labels.v1-fixture.tsv"}) {
    SCOPED_TRACE(labels);
    const std::string l = " --scannet-labels " + quote((source_dir() / "tests/data/scannet" / labels).string());
    const std::string s = quote(scan.string());
    RunResult r = run(cmd("csg-localize", s + " -t cup -q" + l));
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(json::parse(r.out)["format"], "csg-localization");
    r = run(cmd("csg-search", s + " --policies frontier,csg-os --episodes-per-scene 1 --quiet" + l));
    EXPECT_EQ(r.exit_code, 0) << r.err;
    r = run(cmd("csg-knowledge", "check " + s + l));
    EXPECT_EQ(r.exit_code, 0) << r.err;
    r = run(cmd("csg-build", s + " --summary none" + l));
    EXPECT_EQ(r.exit_code, 0) << r.err;
  }
  for (const char* t : {"csg-localize", "csg-search"}) {
    const RunResult r =
        run(cmd(t, quote(scan.string()) + (std::string(t) == "csg-localize" ? " -t cup -q" : " --quiet")));
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find("give --scannet-labels"), std::string::npos) << r.err;
    EXPECT_NE(run(cmd(t, "--help")).out.find("--scannet-labels"), std::string::npos) << t;
  }
}

}  // namespace

namespace {

// An explicit FIFO given as a scene, as --labels or as WordNet's noun.exc hung; /dev/zero was read
// as empty; a symbolic-link loop was "no such file or folder". Every one is exit 3 by name, at once.
TEST(Reliability, FifosDevicesAndLinkLoopsGivenAsInputsAreRefusedAtOnce) {
  TempDir tmp;
  ASSERT_EQ(::mkfifo((tmp / "scene.json").c_str(), 0600), 0);
  ASSERT_EQ(::mkfifo((tmp / "labels.csv").c_str(), 0600), 0);
  fs::create_symlink("loop-b.json", tmp / "loop-a.json");
  fs::create_symlink("loop-a.json", tmp / "loop-b.json");
  fs::create_directories(tmp / "wn");
  for (const char* f : {"index.noun", "data.noun"}) {
    const fs::path real = fs::path("/usr/share/wordnet") / f;
    if (fs::exists(real)) fs::create_symlink(real, tmp / "wn" / f);
  }
  ASSERT_EQ(::mkfifo((tmp / "wn/noun.exc").c_str(), 0600), 0);
  const std::string dsg = quote((source_dir() / "tests/data/bad/spark_dsg/ok_dsg.json").string());
  struct Case {
    std::string tool, args, problem;
  };
  std::vector<Case> cases = {{"csg-build", quote((tmp / "scene.json").string()), "FIFO"},
      {"csg-build", dsg + " --labels " + quote((tmp / "labels.csv").string()), "FIFO"},
      {"csg-build", dsg + " --labels /dev/zero", "character device"},
      {"csg-build", quote((tmp / "loop-a.json").string()), "too many levels of symbolic links"},
      {"csg-localize", quote(kScene.string()) + " -t mug -q --vectors /dev/urandom", "character device"}};
  if (fs::exists(tmp / "wn/index.noun"))
    cases.push_back(
        {"csg-localize", quote(kScene.string()) + " -t mug -q --wordnet " + quote((tmp / "wn").string()), "FIFO"});
  for (const Case& c : cases) {
    SCOPED_TRACE(c.tool + " " + c.args);
    const RunResult r = run("timeout 60 " + cmd(c.tool, c.args));
    EXPECT_EQ(r.exit_code, 3) << r.err;  // 124 would be the timeout: a hang
    EXPECT_NE(r.err.find(c.problem), std::string::npos) << r.err;
  }
}

}  // namespace
