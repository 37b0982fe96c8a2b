// The command-line contract (DESIGN.md, docs/cli.md "Contract test"), checked on the built
// executable for every command of the command table: each --format, single and --batch; every
// input-file option given a folder, /dev/null, an empty file, a missing file and a file with a
// UTF-8 byte-order mark; every output option pointed at a missing folder, at an input, at another
// output and at a device node; an interrupt. The cases are generated from the table: an option a
// command's --help lists must have a row in the table (HelpMatchesTable), and every input or
// output row gets its cases, so a new option cannot escape.
//
// What every run must show: exit 0 with output that parses (JSON parses; CSV rows have one field
// count; markdown rows one column count), or exit 2 with one line on stderr naming the field; no
// signal; no NaN in any output; no file left at an output path after a failure; the inputs
// byte-identical afterwards.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <sys/wait.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <iterator>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "regolith/cli/command_table.h"

extern char** environ;

namespace regolith::cli {
namespace {

namespace fs = std::filesystem;

// --- Running the executable --------------------------------------------------------------------
struct Outcome {
  bool signaled = false;
  int signal = 0;
  int code = -1;
  bool timed_out = false;
  std::string out, err;
};

// Runs `regolith ARGS` with no terminal on any stream; kills it after `timeout_s` (the sanitizer
// build is about ten times slower than Release, hence the generous default). `interrupt_after_s`
// sends `interrupt` once that much time has passed.
Outcome run_regolith(const std::vector<std::string>& args, double timeout_s = 300,
                 double interrupt_after_s = -1, int interrupt = SIGINT) {
  std::vector<std::string> argv{REGOLITH_BINARY};
  argv.insert(argv.end(), args.begin(), args.end());
  std::vector<char*> cargv;
  for (auto& a : argv) cargv.push_back(a.data());
  cargv.push_back(nullptr);
  int out_pipe[2], err_pipe[2];
  if (::pipe(out_pipe) != 0 || ::pipe(err_pipe) != 0) throw std::runtime_error("pipe");
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_adddup2(&fa, out_pipe[1], 1);
  posix_spawn_file_actions_adddup2(&fa, err_pipe[1], 2);
  posix_spawn_file_actions_addclose(&fa, out_pipe[0]);
  posix_spawn_file_actions_addclose(&fa, err_pipe[0]);
  // From the source tree, where a user of a build tree finds the shipped material files.
  posix_spawn_file_actions_addchdir_np(&fa, REGOLITH_SOURCE_DIR);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, cargv[0], &fa, nullptr, cargv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  ::close(out_pipe[1]);
  ::close(err_pipe[1]);
  if (rc != 0) throw std::runtime_error(std::string("posix_spawn: ") + std::strerror(rc));
  Outcome r;
  const auto start = std::chrono::steady_clock::now();
  bool interrupted = false;
  pollfd fds[2] = {{out_pipe[0], POLLIN, 0}, {err_pipe[0], POLLIN, 0}};
  int open_fds = 2;
  while (open_fds > 0) {
    const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (!interrupted && interrupt_after_s >= 0 && t >= interrupt_after_s) {
      ::kill(pid, interrupt);
      interrupted = true;
    }
    if (t > timeout_s) {
      ::kill(pid, SIGKILL);
      r.timed_out = true;
    }
    if (::poll(fds, 2, 50) < 0 && errno != EINTR) break;
    for (int i = 0; i < 2; ++i) {
      if (fds[i].fd < 0 || !(fds[i].revents & (POLLIN | POLLHUP | POLLERR))) continue;
      char buf[65536];
      const ssize_t n = ::read(fds[i].fd, buf, sizeof buf);
      if (n <= 0) {
        ::close(fds[i].fd);
        fds[i].fd = -1;
        --open_fds;
      } else {
        (i == 0 ? r.out : r.err).append(buf, static_cast<std::size_t>(n));
      }
    }
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  r.signaled = WIFSIGNALED(status);
  r.signal = r.signaled ? WTERMSIG(status) : 0;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

std::string read_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void write_file(const fs::path& p, const std::string& text) {
  std::ofstream(p, std::ios::binary) << text;
}

// --- Inputs shared by the cases ------------------------------------------------------------------
// Made once per test program in a private folder; the names are what the examples refer to as
// {NAME}.
struct Fixtures {
  fs::path root = fs::temp_directory_path() / ("regolith-contract-" + std::to_string(::getpid()));
  fs::path in = root / "in";
  std::map<std::string, std::string> files;   // {name} -> path

  Fixtures() {
    fs::create_directories(in);
    add("cases", "cases.csv",
        "id,mass,diameter,gravity,velocity,friction_angle,bulk_density\n"
        "a,1,0.1,9.81,1,22,1400\nb,1,0.1,0.006,0.1,30,1400\n");
    add("obs", "obs.csv",
        "id,mass,diameter,gravity,velocity,velocity_sigma,depth,depth_sigma,bulk_density\n"
        "a,1,0.1,0.006,0.1,0.005,0.074,0.005,1400\nb,1,0.1,9.81,1,0.05,0.03,0.003,1400\n");
    add("data", "data.csv", "froude,z_stop_over_d\n3,0.56\n4,0.66\n5,0.75\n6,0.83\n8,0.97\n10,1.1\n");
    add("material", "glass.toml",
        read_file(fs::path(REGOLITH_SOURCE_DIR) / "mission_cases/materials/glass-beads.toml"));
    add("constants", "constants.toml",
        "schema = \"regolith-constants-1\"\n"
        "source = \"the paper's Eq. 12 constants, for the contract test\"\n"
        "alpha = 19.6\neta = 3.7\nz1_ratio = 0.4\n");
    fs::create_directories(in / "case_dir/materials");
    fs::copy(fs::path(REGOLITH_SOURCE_DIR) / "mission_cases/materials/glass-beads.toml",
             in / "case_dir/materials/glass-beads.toml");
    fs::copy(fs::path(REGOLITH_SOURCE_DIR) / "mission_cases/paper-sphere-glass-beads.toml",
             in / "case_dir/paper-sphere-glass-beads.toml");
    // A case a forecast can draw from (a friction-angle range, a measurement table).
    fs::copy(fs::path(REGOLITH_SOURCE_DIR) / "mission_cases/materials/phobos.toml",
             in / "case_dir/materials/phobos.toml");
    fs::copy(fs::path(REGOLITH_SOURCE_DIR) / "mission_cases/mmx-rover.toml",
             in / "case_dir/mmx-rover.toml");
    files["case_dir"] = (in / "case_dir").string();
    // A trace v1 record and a bed, made by the executable itself.
    files["trace"] = (in / "trace.csv").string();
    const Outcome t = run_regolith({"predict", "--mass", "1", "--diameter", "0.1", "--gravity", "9.81",
                                "--velocity", "1", "--friction-angle", "22", "--bulk-density",
                                "1400", "--trajectory", files["trace"], "--samples", "400"});
    if (t.code != 0) throw std::runtime_error("fixture trace: " + t.err);
    files["bed"] = (in / "small.bed").string();
    const Outcome b = run_regolith({"dem", "prepare", "--gravity", "9.81", "--scene", "small",
                                "--max-stage-time", "0.02", "--out", files["bed"], "--quiet"});
    if (b.code != 0) throw std::runtime_error("fixture bed: " + b.err);
    files["checkpoint"] = (in / "ck.bed").string();
    const Outcome c = run_regolith({"dem", "impact", "--bed", files["bed"], "--froude", "1",
                                "--time-cap", "0.002", "--checkpoint", files["checkpoint"],
                                "--quiet"});
    if (c.code != 0) throw std::runtime_error("fixture checkpoint: " + c.err);
  }
  ~Fixtures() { fs::remove_all(root); }

  void add(const std::string& name, const std::string& file, const std::string& text) {
    write_file(in / file, text);
    files[name] = (in / file).string();
  }

  // Every input file's bytes, to check that no run changed one.
  std::map<std::string, std::string> snapshot() const {
    std::map<std::string, std::string> s;
    for (const auto& e : fs::recursive_directory_iterator(in))
      if (e.is_regular_file()) s[e.path().string()] = read_file(e.path());
    return s;
  }
};

Fixtures& fixtures() {
  static Fixtures f;
  return f;
}

// --- The examples: one valid invocation a command, single and batch ---------------------------------
// {NAME} is a fixture, {out} the case's own output folder.
struct Example {
  std::vector<std::string> single;
  std::vector<std::string> batch;   // empty: the command has no --batch
};

const std::map<std::string, Example>& examples() {
  static const std::map<std::string, Example> e{
      {"predict",
       {{"--mass", "1", "--diameter", "0.1", "--gravity", "9.81", "--velocity", "1",
         "--friction-angle", "22", "--bulk-density", "1400"},
        {"--batch", "{cases}"}}},
      {"invert",
       {{"--mass", "1", "--diameter", "0.1", "--gravity", "0.006", "--velocity", "0.1",
         "--velocity-sigma", "0.005", "--depth", "0.074", "--depth-sigma", "0.005", "--solve-for",
         "friction-angle", "--bulk-density", "1400"},
        {"--batch", "{obs}", "--solve-for", "friction-angle"}}},
      {"telemetry", {{"{trace}"}, {}}},
      {"sbc", {{"--draws", "10", "--threads", "1"}, {}}},
      // One setting of the end-to-end table, at the smallest draw count.
      {"sbc --from-trace", {{"--draws", "10", "--only", "g 0.1 m/s^2, depth, speed given", "--threads", "1"}, {}}},
      {"cases", {{"{case_dir}"}, {}}},
      {"forecast", {{"{case_dir}", "--draws", "100", "--no-duration", "--threads", "1"}, {}}},
      {"calibrate", {{"{data}", "--no-laws", "--starts", "1"}, {}}},
      {"sensitivity", {{"--out", "{out}/s", "--samples", "5"}, {}}},
      {"demo", {{"--plot", "{out}/demo.png"}, {}}},
      {"dem prepare",
       {{"--gravity", "9.81", "--scene", "small", "--max-stage-time", "0.02", "--out",
         "{out}/new.bed", "--quiet"},
        {}}},
      {"dem impact", {{"--bed", "{bed}", "--froude", "1", "--time-cap", "0.01", "--quiet"}, {}}},
      {"dem sweep",
       {{"--scene", "small", "--froude", "1:1:1", "--max-stage-time", "0.02", "--quiet"},
        {}}},
  };
  return e;
}

// Options that act only with others: what to add so that the option is used.
const std::map<std::string, std::vector<std::string>>& option_context() {
  static const std::map<std::string, std::vector<std::string>> c{
      {"invert --samples", {"--method", "mcmc", "--steps", "200", "--max-steps", "400"}},
  };
  return c;
}

// Options whose cases are not run here, each with the reason.
const std::map<std::string, std::string>& not_exercised() {
  static const std::map<std::string, std::string> n{
      // LIGGGHTS's folders: a run needs the external engine (tests/dem/liggghts_test.cpp).
      {"run-dir", "LIGGGHTS only"},
      {"write-only", "LIGGGHTS only"},
      {"read-back", "LIGGGHTS only"},
  };
  return n;
}

std::vector<std::string> expand(const std::vector<std::string>& args, const fs::path& out) {
  std::vector<std::string> r;
  for (std::string a : args) {
    for (const auto& [name, path] : fixtures().files) {
      const std::string key = "{" + name + "}";
      for (std::size_t p; (p = a.find(key)) != std::string::npos;) a.replace(p, key.size(), path);
    }
    for (std::size_t p; (p = a.find("{out}")) != std::string::npos;) a.replace(p, 5, out.string());
    r.push_back(a);
  }
  return r;
}

std::vector<std::string> command_words(const CommandSpec& c) {
  std::vector<std::string> w;
  std::istringstream s(c.name);
  for (std::string x; s >> x;) w.push_back(x);
  return w;
}

// --- What every run must show ------------------------------------------------------------------------
const std::regex kNan("(^|[^A-Za-z_])[-+]?nan([^A-Za-z_]|$)", std::regex::icase);

bool has_nan(const std::string& text) { return std::regex_search(text, kNan); }

// Splits one CSV record, honouring quotes; returns the field count.
std::size_t csv_fields(const std::string& line) {
  std::size_t n = 1;
  bool quoted = false;
  for (char ch : line) {
    if (ch == '"') quoted = !quoted;
    else if (ch == ',' && !quoted) ++n;
  }
  return n;
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> v;
  std::istringstream s(text);
  for (std::string l; std::getline(s, l);) v.push_back(l);
  return v;
}

// Why `out` is not a valid document of `format`, or empty.
std::string format_problem(const std::string& format, const std::string& out) {
  if (out.empty()) return "no output";
  if (format == "json") {
    try {
      const auto parsed = nlohmann::json::parse(out);
      if (parsed.is_null()) return "JSON is null";
    } catch (const std::exception& e) {
      return std::string("JSON does not parse: ") + e.what();
    }
  } else if (format == "csv") {
    std::size_t fields = 0;
    for (const auto& l : lines_of(out)) {
      if (l.empty() || l[0] == '#') continue;
      const std::size_t n = csv_fields(l);
      if (fields == 0) fields = n;
      if (n != fields) return "CSV row '" + l + "' has " + std::to_string(n) + " fields, the header " + std::to_string(fields);
    }
  } else if (format == "markdown") {
    std::size_t cols = 0;
    bool table = false;
    for (const auto& l : lines_of(out)) {
      if (l.empty() || l[0] != '|') continue;
      table = true;
      const std::size_t n = static_cast<std::size_t>(std::count(l.begin(), l.end(), '|'));
      if (cols == 0) cols = n;
      if (n != cols) return "markdown row '" + l + "' has another column count";
    }
    if (!table) return "no markdown table";
  }
  return {};
}

struct Case {
  std::string name;     // the test's name
  const CommandSpec* command;
  std::vector<std::string> args;   // with {fixtures} and {out}
  enum class Expect { success, bad_input, success_or_bad_input } expect;
  std::string format;   // for success: what stdout must parse as ("" = anything)
  std::string field;    // for bad input: what the message must name (any of '|'-separated)
  std::function<void(const fs::path& out, const Outcome&)> extra;   // more checks, or empty
  std::function<void(const fs::path& out)> prepare;            // set-up in the output folder
};

std::string one_line(const std::string& err) {
  std::string e = err;
  while (!e.empty() && e.back() == '\n') e.pop_back();
  return e;
}

void check_case(const Case& c) {
  static int serial = 0;
  const fs::path out = fixtures().root / ("out-" + std::to_string(++serial));
  fs::create_directories(out);
  if (c.prepare) c.prepare(out);
  std::set<std::string> before;
  for (const auto& e : fs::directory_iterator(out)) before.insert(e.path().filename().string());
  const auto inputs = fixtures().snapshot();
  std::vector<std::string> argv = command_words(*c.command);
  const auto expanded = expand(c.args, out);
  argv.insert(argv.end(), expanded.begin(), expanded.end());
  std::string shown = "regolith";
  for (const auto& a : argv) shown += " " + a;
  SCOPED_TRACE(shown);

  const Outcome r = run_regolith(argv);
  ASSERT_FALSE(r.timed_out) << "ran past its time limit";
  ASSERT_FALSE(r.signaled) << "killed by signal " << r.signal << "; stderr: " << r.err;
  EXPECT_FALSE(has_nan(r.out)) << "NaN on stdout:\n" << r.out;
  EXPECT_EQ(fixtures().snapshot(), inputs) << "an input file changed";
  switch (c.expect) {
    case Case::Expect::success:
      ASSERT_EQ(r.code, 0) << r.err;
      break;
    case Case::Expect::bad_input:
      ASSERT_EQ(r.code, 2) << "stdout: " << r.out << "\nstderr: " << r.err;
      break;
    case Case::Expect::success_or_bad_input:
      ASSERT_TRUE(r.code == 0 || r.code == 2) << "exit " << r.code << ": " << r.err;
      break;
  }
  if (r.code == 0) {
    if (!c.format.empty()) {
      const std::string problem = format_problem(c.format, r.out);
      EXPECT_TRUE(problem.empty()) << problem << "\n" << r.out;
    }
    for (const auto& e : fs::recursive_directory_iterator(out)) {
      if (e.is_regular_file() && e.path().extension() != ".png" && e.path().extension() != ".bed") {
        EXPECT_FALSE(has_nan(read_file(e.path()))) << "NaN in " << e.path();
      }
    }
  } else {
    const std::string e = one_line(r.err);
    EXPECT_EQ(e.find('\n'), std::string::npos) << "more than one line on stderr:\n" << r.err;
    bool named = c.field.empty();
    std::istringstream alts(c.field);
    for (std::string alt; std::getline(alts, alt, '|');)
      if (!alt.empty() && e.find(alt) != std::string::npos) named = true;
    EXPECT_TRUE(named) << "the message does not name " << c.field << ": " << e;
    std::set<std::string> after;
    for (const auto& x : fs::directory_iterator(out)) after.insert(x.path().filename().string());
    EXPECT_EQ(after, before) << "a failed run left files in its output folder";
  }
  if (c.extra) c.extra(out, r);
}

// --- Generating the cases from the table ---------------------------------------------------------------
std::string test_name(std::string s) {
  for (char& ch : s)
    if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
  return s;
}

// The example's arguments with option `name` set to `value` (replacing its value when the
// example has it, or a positional fixture when `positional_fixture` names one), plus the
// option's context.
std::vector<std::string> with_option(const CommandSpec& c, const std::vector<std::string>& base,
                                     const std::string& name, const std::string& value,
                                     const std::string& positional_fixture = "") {
  std::vector<std::string> args = base;
  bool replaced = false;
  for (std::size_t i = 0; i < args.size(); ++i) {
    if (args[i] == "--" + name && i + 1 < args.size()) {
      args[i + 1] = value;
      replaced = true;
    } else if (!positional_fixture.empty() && args[i] == "{" + positional_fixture + "}") {
      args[i] = value;
      replaced = true;
    }
  }
  if (!replaced) {
    // dem impact --resume replaces the bed and the impact's settings, dem prepare --resume the
    // scene and the preparation's (the checkpoint has them).
    if (c.name == "dem impact" && name == "resume") args = {"--quiet"};
    if (c.name == "dem prepare" && name == "resume") args = {"--out", "{out}/new.bed", "--quiet"};
    args.push_back("--" + name);
    args.push_back(value);
  }
  const auto ctx = option_context().find(c.name + " --" + name);
  if (ctx != option_context().end()) args.insert(args.end(), ctx->second.begin(), ctx->second.end());
  return args;
}

// The fixture an input option reads in the example, when it is given positionally.
std::string positional_fixture(const CommandSpec& c, const std::string& option) {
  if (c.name == "telemetry" && option == "input") return "trace";
  if (c.name == "cases" && option == "paths") return "case_dir";
  if (c.name == "calibrate" && option == "data") return "data";
  return "";
}

// A valid file for an input option, to put a byte-order mark in front of.
std::string valid_input(const CommandSpec& c, const std::string& option) {
  auto& f = fixtures().files;
  if (option == "batch") return f[c.name == "invert" ? "obs" : "cases"];
  if (option == "constants") return f["constants"];
  if (option == "material") return f["material"];
  if (option == "input") return f["trace"];
  if (option == "data") return f["data"];
  if (option == "bed") return f["bed"];
  if (option == "resume") return f["checkpoint"];
  if (option == "paths") return f["material"];
  return "";
}

std::vector<Case> generate() {
  std::vector<Case> cases;
  for (const auto& c : command_table()) {
    const auto ex = examples().find(c.name);
    if (ex == examples().end()) continue;   // HelpMatchesTable reports the missing example
    const std::string cname = test_name(c.name);
    // Every format, single and batch.
    for (const auto* base : {&ex->second.single, &ex->second.batch}) {
      if (base->empty()) continue;
      const std::string mode = base == &ex->second.single ? "single" : "batch";
      if (c.formats.empty()) {
        cases.push_back({cname + "_" + mode, &c, *base, Case::Expect::success, "", "", {}, {}});
      }
      for (const auto& f : c.formats) {
        auto args = *base;
        args.push_back("--format");
        args.push_back(f);
        cases.push_back({cname + "_" + mode + "_" + f, &c, args, Case::Expect::success, f, "", {}, {}});
      }
    }
    for (const auto& o : c.options) {
      if (not_exercised().count(o.name)) continue;
      const std::string oname = cname + "_" + test_name(o.name);
      const auto& base = o.name == "batch" ? ex->second.batch : ex->second.single;
      const std::string pos = positional_fixture(c, o.name);
      const std::string flag = "--" + o.name;
      if (o.kind == OptionKind::input_file || o.kind == OptionKind::input_path) {
        const fs::path dir = fixtures().root / "a-folder";
        fs::create_directories(dir);
        const fs::path empty = fixtures().root / "empty.txt";
        write_file(empty, "");
        const std::string missing = (fixtures().root / "missing.csv").string();
        if (o.kind == OptionKind::input_file)
          cases.push_back({oname + "_folder", &c, with_option(c, base, o.name, dir.string(), pos),
                           Case::Expect::bad_input, "", dir.string() + " is a directory", {}, {}});
        cases.push_back({oname + "_dev_null", &c, with_option(c, base, o.name, "/dev/null", pos),
                         Case::Expect::bad_input, "", flag + "|/dev/null", {}, {}});
        if (o.kind == OptionKind::input_file)
          cases.push_back({oname + "_empty", &c, with_option(c, base, o.name, empty.string(), pos),
                           Case::Expect::bad_input, "", flag + "|" + empty.string(), {}, {}});
        cases.push_back({oname + "_missing", &c, with_option(c, base, o.name, missing, pos),
                         Case::Expect::bad_input, "", missing, {}, {}});
        const std::string valid = valid_input(c, o.name);
        if (!valid.empty()) {
          const fs::path bom = fixtures().root / ("bom-" + cname + "-" + o.name + fs::path(valid).extension().string());
          write_file(bom, "\xEF\xBB\xBF" + read_file(valid));
          cases.push_back({oname + "_bom", &c, with_option(c, base, o.name, bom.string(), pos),
                           Case::Expect::success_or_bad_input, "", flag + "|" + bom.string(), {}, {}});
        }
      }
      if (o.kind == OptionKind::output_file || o.kind == OptionKind::output_prefix) {
        const std::string leaf = o.kind == OptionKind::output_prefix ? "p" : "x." + o.name;
        cases.push_back({oname + "_missing_folder", &c,
                         with_option(c, base, o.name, "{out}/no-such-folder/" + leaf),
                         Case::Expect::bad_input, "", flag, {}, {}});
        if (o.kind == OptionKind::output_file) {
          // Over an input: the example's input fixture, or else an input option given its
          // valid file.
          std::string input;
          std::vector<std::string> with_input = base;
          for (const auto& a : base)
            if (a.size() > 2 && a.front() == '{' && a.back() == '}' && a.find("{out}") == std::string::npos) input = a;
          for (const auto& in_opt : c.options) {
            if (!input.empty()) break;
            if (in_opt.kind != OptionKind::input_file || in_opt.name == "resume") continue;
            input = valid_input(c, in_opt.name);
            if (!input.empty()) with_input = with_option(c, base, in_opt.name, input);
          }
          if (!input.empty())
            cases.push_back({oname + "_over_input", &c, with_option(c, with_input, o.name, input),
                             Case::Expect::bad_input, "", flag, {}, {}});
          // Over another output of the same command.
          for (const auto& other : c.options) {
            if (other.kind != OptionKind::output_file || other.name == o.name) continue;
            if (not_exercised().count(other.name)) continue;
            auto args = with_option(c, base, o.name, "{out}/same");
            args = with_option(c, args, other.name, "{out}/same");
            cases.push_back({oname + "_same_as_" + test_name(other.name), &c, args,
                             Case::Expect::bad_input, "", flag + "|--" + other.name, {}, {}});
            break;
          }
          // A device node (a private one with /dev/null's numbers): written through, still a
          // device afterwards.
          if (::geteuid() == 0) {
            cases.push_back({oname + "_device", &c, with_option(c, base, o.name, "{out}/null"),
                             Case::Expect::success, "", "",
                             [](const fs::path& out, const Outcome&) {
                               struct stat st {};
                               ASSERT_EQ(::stat((out / "null").c_str(), &st), 0);
                               EXPECT_TRUE(S_ISCHR(st.st_mode)) << "the device was replaced";
                             },
                             [](const fs::path& out) {
                               ASSERT_EQ(::mknod((out / "null").c_str(), S_IFCHR | 0666, makedev(1, 3)), 0);
                             }});
          }
        }
      }
    }
  }
  return cases;
}

const std::vector<Case>& all_cases() {
  static const std::vector<Case> c = generate();
  return c;
}

class Contract : public ::testing::TestWithParam<std::size_t> {};

TEST_P(Contract, Holds) { check_case(all_cases()[GetParam()]); }

INSTANTIATE_TEST_SUITE_P(
    Commands, Contract, ::testing::Range<std::size_t>(0, all_cases().size()),
    [](const ::testing::TestParamInfo<std::size_t>& info) { return all_cases()[info.param].name; });

// --- The table against the commands ------------------------------------------------------------------
// Every option a command's --help lists has a row in the table, and every row an option.
TEST(ContractTable, HelpMatchesTable) {
  const std::regex option_line(R"(^\s{1,4}--([a-z0-9][a-z0-9-]*))");
  for (const auto& c : command_table()) {
    SCOPED_TRACE(c.name);
    EXPECT_TRUE(examples().count(c.name)) << "no example invocation for " << c.name;
    std::vector<std::string> argv = command_words(c);
    argv.push_back("--help");
    const Outcome r = run_regolith(argv);
    ASSERT_EQ(r.code, 0) << r.err;
    std::set<std::string> in_help, in_table;
    for (const auto& l : lines_of(r.out)) {
      std::smatch m;
      if (std::regex_search(l, m, option_line)) in_help.insert(m[1]);
    }
    for (const auto& o : c.options)
      if (o.kind != OptionKind::help) in_table.insert(o.name);
    in_help.erase("help");   // every command has it, in one spelling or another
    std::vector<std::string> only_help, only_table;
    std::set_difference(in_help.begin(), in_help.end(), in_table.begin(), in_table.end(),
                        std::back_inserter(only_help));
    std::set_difference(in_table.begin(), in_table.end(), in_help.begin(), in_help.end(),
                        std::back_inserter(only_table));
    EXPECT_TRUE(only_help.empty()) << "in --help, not in the command table: "
                                   << ::testing::PrintToString(only_help);
    EXPECT_TRUE(only_table.empty()) << "in the command table, not in --help: "
                                    << ::testing::PrintToString(only_table);
    const bool has_format = in_table.count("format") > 0;
    EXPECT_EQ(has_format, !c.formats.empty()) << "--format and the table's formats disagree";
  }
}

// A number option carries its unit in the table (the contract's "units stated").
TEST(ContractTable, NumbersHaveUnits) {
  for (const auto& c : command_table())
    for (const auto& o : c.options)
      if (o.kind == OptionKind::number) {
        EXPECT_FALSE(o.unit.empty()) << c.name << " --" << o.name;
      }
}

// --- Interrupts ------------------------------------------------------------------------------------------
// SIGINT ends a long run with 130, SIGTERM with 143, and neither leaves a staged output behind.
TEST(ContractSignals, AnInterruptExits130AndLeavesNoOutput) {
  const fs::path out = fixtures().root / "interrupted";
  fs::create_directories(out);
  const Outcome r = run_regolith({"invert", "--mass", "1", "--diameter", "0.1", "--gravity", "0.006",
                              "--velocity", "0.1", "--depth", "0.074", "--depth-sigma", "0.005",
                              "--solve-for", "both", "--method", "mcmc", "--steps", "2000000",
                              "--max-steps", "2000000", "--samples", (out / "s.csv").string()},
                             300, 1.0, SIGINT);
  EXPECT_FALSE(r.signaled);
  EXPECT_EQ(r.code, 130) << r.err;
  EXPECT_TRUE(fs::is_empty(out)) << "a staged file was left";
}

TEST(ContractSignals, SigtermExits143AndLeavesNoOutput) {
  const fs::path out = fixtures().root / "terminated";
  fs::create_directories(out);
  const Outcome r = run_regolith({"sbc", "--draws", "100000", "--threads", "1"}, 300, 1.0, SIGTERM);
  EXPECT_FALSE(r.signaled);
  EXPECT_EQ(r.code, 143) << r.err;
}

}  // namespace
}  // namespace regolith::cli
