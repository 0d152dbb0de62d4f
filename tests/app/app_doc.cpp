// tests/app/app_doc.cpp — the generated parts of docs/app.md, and the check that keeps them true.
//   app_doc table                      the task table, from VehicleApp::task(i) (the compiled table)
//   app_doc flow <firmware/app>        the data-flow diagram (Mermaid), read from vehicle_app.{hpp,cpp}
//   app_doc check <docs/app.md> <firmware/app>
//                                      fails naming the first doc line that differs from the code
// The flow is read from the source: each task_<name> body's calls on the HAL drivers (a.hal_.x.f)
// and on the app's members (a.m_.f, a.m_ = ...), the members' types from vehicle_app.hpp, and the
// constructor's wiring (mission_(planner_, ...)). Which way data goes in a call is kFlows below;
// a call missing from it, or an entry no task makes, is an error, so the picture cannot go stale.
#include <algorithm>
#include <cstdio>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "firmware/app/vehicle_app.hpp"

namespace {

using rdv::app::VehicleApp;

// Which way the data goes in each call a task makes: In = from the callee to the task, Out = from
// the task to the callee, Both = arguments in and a result out. Receivers: HAL drivers by their
// VehicleHal name ("hal.sonar"), members by name ("tracker_").
enum class Dir { In, Out, Both };
struct Flow {
  const char* call;
  Dir dir;
};
constexpr Flow kFlows[] = {
    {"hal.navigation.latest", Dir::In},  {"hal.sonar.poll", Dir::In},
    {"hal.hadcp.poll", Dir::In},         {"hal.clock.now_us", Dir::In},
    {"hal.autopilot.command", Dir::Out}, {"hal.log.write", Dir::Out},
    {"tracker_.update", Dir::Out},       {"tracker_.ready", Dir::In},
    {"tracker_.advance_to", Dir::Out},   {"tracker_.confirmed_count", Dir::In},
    {"current_.assimilate", Dir::Out},   {"current_.ready", Dir::In},
    {"current_.version", Dir::In},       {"link_.poll", Dir::Out},
    {"link_.receive", Dir::In},          {"link_.send", Dir::Out},
    {"link_.pop_outcome", Dir::In},      {"mission_.on_leader_heard", Dir::Out},
    {"mission_.on_request", Dir::Out},   {"mission_.pop_outgoing", Dir::In},
    {"mission_.tick", Dir::Out},         {"mission_.pop_event", Dir::In},
    {"mission_.state", Dir::In},         {"mission_.replans", Dir::In},
    {"planner_.slice", Dir::Out},        {"guidance_.update", Dir::Both},
    {"guidance_.mode", Dir::In},         {"guidance_.cross_track_m", Dir::In},
};
// The app's private helpers a task calls, and the HAL call each stands for.
const std::map<std::string, std::string> kHelpers = {
    {"log", "hal.log.write"}, {"log_event", "hal.log.write"}, {"now_s", "hal.clock.now_us"}};

struct Error {
  std::string what;
};

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw Error{"cannot read " + path};
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<std::string> split_lines(const std::string& text) {
  std::vector<std::string> lines;
  std::stringstream s(text);
  for (std::string l; std::getline(s, l);) lines.push_back(l);
  return lines;
}

std::string ms_per_s(std::uint64_t us_per_s) {
  char b[32];
  if (us_per_s % 1000 == 0)
    std::snprintf(b, sizeof b, "%llu ms/s", static_cast<unsigned long long>(us_per_s / 1000));
  else
    std::snprintf(b, sizeof b, "%.1f ms/s", static_cast<double>(us_per_s) / 1000.0);
  return b;
}

// --- the table ------------------------------------------------------------------------------
const char* const kTableHeader[] = {"task", "rate", "budget", "priority", "rate x budget"};
constexpr std::size_t kCodeColumns = 5;

std::vector<std::string> task_cells(std::size_t i) {
  const auto& t = VehicleApp::task(i);
  const std::uint64_t share = static_cast<std::uint64_t>(t.rate_hz) * t.budget_us;
  return {t.name, std::to_string(t.rate_hz) + " Hz", std::to_string(t.budget_us) + " us", std::to_string(t.priority),
          ms_per_s(share)};
}

std::string utilisation_line() {
  std::uint64_t sum = 0;
  for (std::size_t i = 0; i < VehicleApp::task_count(); ++i)
    sum += static_cast<std::uint64_t>(VehicleApp::task(i).rate_hz) * VehicleApp::task(i).budget_us;
  return "Loop " + std::to_string(VehicleApp::kLoopHz) + " Hz (" + std::to_string(1000 / VehicleApp::kLoopHz) +
         " ms frames); utilisation " + ms_per_s(sum) + " of the 1000 ms/s `RDV_CHECK_TASK_TABLE` allows.";
}

std::string row(const std::vector<std::string>& cells) {
  std::string s = "|";
  for (const auto& c : cells) s += " " + c + " |";
  return s;
}

std::string table_markdown() {
  std::string out = row({std::begin(kTableHeader), std::end(kTableHeader)}) + "\n|---|---|---|---|---|\n";
  for (std::size_t i = 0; i < VehicleApp::task_count(); ++i) out += row(task_cells(i)) + "\n";
  return out + "\n" + utilisation_line() + "\n";
}

std::vector<std::string> cells_of(const std::string& line) {
  std::vector<std::string> cells;
  std::size_t p = line.find('|');
  while (p != std::string::npos) {
    const std::size_t q = line.find('|', p + 1);
    if (q == std::string::npos) break;
    std::string c = line.substr(p + 1, q - p - 1);
    const auto b = c.find_first_not_of(' ');
    const auto e = c.find_last_not_of(' ');
    cells.push_back(b == std::string::npos ? "" : c.substr(b, e - b + 1));
    p = q;
  }
  return cells;
}

// --- the flow -------------------------------------------------------------------------------
struct Member {
  std::string type;  // e.g. world::ObstacleTracker
  bool component;    // a firmware component (else a plain hal:: data struct)
};

struct Source {
  std::map<std::string, Member> members;                    // name_ -> type
  std::map<std::string, std::string> drivers;               // VehicleHal name -> hal:: type
  std::vector<std::pair<std::string, std::string>> wiring;  // member -> member or hal.<driver>
  std::map<std::string, std::string> bodies;                // task name -> body text
};

Source read_source(const std::string& app_dir) {
  Source src;
  const std::string hpp = read_file(app_dir + "/vehicle_app.hpp");
  const std::string cpp = read_file(app_dir + "/vehicle_app.cpp");
  const std::regex member(R"(\n\s+((world|plan|mission|comms|hal)::\w+) (\w+_)(\{\})?;)");
  for (std::sregex_iterator it(hpp.begin(), hpp.end(), member), end; it != end; ++it)
    src.members[(*it)[3]] = Member{(*it)[1], (*it)[2] != "hal"};
  const std::size_t hal_begin = hpp.find("struct VehicleHal {");
  const std::size_t hal_end = hpp.find("};", hal_begin);
  if (hal_begin == std::string::npos || hal_end == std::string::npos)
    throw Error{app_dir + "/vehicle_app.hpp: no `struct VehicleHal { ... };`"};
  const std::string hal = hpp.substr(hal_begin, hal_end - hal_begin);
  const std::regex driver(R"((hal::\w+)& (\w+);)");
  for (std::sregex_iterator it(hal.begin(), hal.end(), driver), end; it != end; ++it) src.drivers[(*it)[2]] = (*it)[1];

  const std::size_t ctor = cpp.find("VehicleApp::VehicleApp(");
  const std::size_t ctor_end = cpp.find('{', ctor);
  if (ctor == std::string::npos || ctor_end == std::string::npos)
    throw Error{app_dir + "/vehicle_app.cpp: no VehicleApp constructor"};
  const std::string init = cpp.substr(ctor, ctor_end - ctor);
  const std::regex init_item(R"((\w+_)\(([^()]*)\))");
  const std::regex arg(R"(hal\.(\w+)|\b(\w+_)\b)");
  for (std::sregex_iterator it(init.begin(), init.end(), init_item), end; it != end; ++it) {
    const std::string m = (*it)[1], args = (*it)[2];
    if (!src.members.count(m) || !src.members[m].component) continue;
    for (std::sregex_iterator a(args.begin(), args.end(), arg); a != end; ++a) {
      const std::string to = (*a)[1].matched ? "hal." + std::string((*a)[1]) : std::string((*a)[2]);
      if ((*a)[1].matched ? src.drivers.count(std::string((*a)[1])) != 0 : src.members.count(to) != 0)
        src.wiring.emplace_back(m, to);
    }
  }

  for (std::size_t i = 0; i < VehicleApp::task_count(); ++i) {
    const std::string name = VehicleApp::task(i).name;
    const std::string head = "void VehicleApp::task_" + name + "(VehicleApp& a) {";
    const std::size_t at = cpp.find(head);
    if (at == std::string::npos)
      throw Error{app_dir + "/vehicle_app.cpp: the table's task '" + name + "' has no `" + head + "`"};
    std::size_t p = at + head.size();
    int depth = 1;
    for (; p < cpp.size() && depth > 0; ++p) depth += cpp[p] == '{' ? 1 : cpp[p] == '}' ? -1 : 0;
    src.bodies[name] = cpp.substr(at + head.size(), p - at - head.size() - 1);
  }
  return src;
}

std::string node_id(const std::string& who) {
  if (who.rfind("hal.", 0) == 0) return "hal_" + who.substr(4);
  return "m_" + who.substr(0, who.size() - 1);
}

// To: data goes from -> to; Both: both ways; Holds: `from` keeps a reference to `to` (constructor).
enum class Arrow { To, Both, Holds };
struct Edge {
  std::string from, to, label;
  Arrow arrow;
};

// One task's edges, in the order its body first mentions each receiver.
void task_edges(const Source& src, const std::string& task, std::set<std::string>& used_calls,
                std::vector<Edge>& edges) {
  const std::string& body = src.bodies.at(task);
  const std::string t = "t_" + task;
  struct Labels {
    bool present = false;
    std::vector<std::string> names;  // the calls, in first-use order (none for a plain read/write)
  };
  struct Use {
    Labels in, out, both;
  };
  std::vector<std::string> order;
  std::map<std::string, Use> uses;
  auto add = [&](const std::string& who, Labels Use::*which, const std::string& label) {
    if (!uses.count(who)) order.push_back(who);
    Labels& l = uses[who].*which;
    l.present = true;
    if (!label.empty() && std::find(l.names.begin(), l.names.end(), label) == l.names.end()) l.names.push_back(label);
  };
  auto add_call = [&](const std::string& who, const std::string& method) {
    const std::string call = who + "." + method;
    for (const Flow& f : kFlows) {
      if (call != f.call) continue;
      used_calls.insert(call);
      add(who, f.dir == Dir::In ? &Use::in : f.dir == Dir::Out ? &Use::out : &Use::both, method);
      return;
    }
    throw Error{"task_" + task + " calls " + call + "(): add it to kFlows in tests/app/app_doc.cpp"};
  };
  const std::regex use(R"(\ba\.(hal_\.(\w+)\.(\w+)\(|(\w+_)\.(\w+)\(|(\w+_)\s*=[^=]|(\w+_)\b|(\w+)\())");
  for (std::sregex_iterator it(body.begin(), body.end(), use), end; it != end; ++it) {
    const auto& m = *it;
    if (m[2].matched) {
      add_call("hal." + std::string(m[2]), m[3]);
    } else if (m[4].matched) {
      const auto mem = src.members.find(m[4]);
      if (mem == src.members.end()) continue;  // configuration or a counter, not data flow
      if (mem->second.component)
        add_call(m[4], m[5]);
      else
        add(m[4], &Use::in, "");  // a field of a data struct (a.nav_.valid)
    } else if (m[6].matched || m[7].matched) {
      const std::string name = m[6].matched ? m[6] : m[7];
      if (src.members.count(name)) add(name, m[6].matched ? &Use::out : &Use::in, "");
    } else {
      const auto h = kHelpers.find(m[8]);
      if (h == kHelpers.end())
        throw Error{"task_" + task + " calls a." + std::string(m[8]) +
                    "(): add it to kHelpers in tests/app/app_doc.cpp"};
      const std::string call = h->second;
      const std::size_t dot = call.rfind('.');
      add_call(call.substr(0, dot), call.substr(dot + 1));
    }
  }
  auto join = [](const Labels& l) {
    std::string s;
    for (const auto& x : l.names) s += (s.empty() ? "" : ", ") + x;
    return s;
  };
  for (const auto& who : order) {
    const Use& u = uses[who];
    if (u.in.present) edges.push_back({node_id(who), t, join(u.in), Arrow::To});
    if (u.out.present) edges.push_back({t, node_id(who), join(u.out), Arrow::To});
    if (u.both.present) edges.push_back({t, node_id(who), join(u.both), Arrow::Both});
  }
}

std::string flow_mermaid(const std::string& app_dir) {
  const Source src = read_source(app_dir);
  std::set<std::string> used_calls;
  std::vector<Edge> edges;
  for (std::size_t i = 0; i < VehicleApp::task_count(); ++i)
    task_edges(src, VehicleApp::task(i).name, used_calls, edges);
  for (const Flow& f : kFlows)
    if (!used_calls.count(f.call))
      throw Error{std::string("kFlows lists ") + f.call +
                  "(), which no task calls: remove it from tests/app/app_doc.cpp"};
  for (const auto& [from, to] : src.wiring) edges.push_back({node_id(from), node_id(to), "", Arrow::Holds});

  std::set<std::string> shown;
  for (const auto& e : edges) shown.insert(e.from), shown.insert(e.to);
  std::string out = "flowchart LR\n  subgraph HAL[\"HAL drivers (VehicleHal)\"]\n";
  for (const auto& [name, type] : src.drivers)
    if (shown.count("hal_" + name)) out += "    hal_" + name + "[\"" + type + "\"]\n";
  out += "  end\n  subgraph TASKS[\"tasks, in table order\"]\n";
  for (std::size_t i = 0; i < VehicleApp::task_count(); ++i) {
    const auto& t = VehicleApp::task(i);
    out += "    t_" + std::string(t.name) + "([\"" + t.name + " " + std::to_string(t.rate_hz) + " Hz\"])\n";
  }
  out += "  end\n  subgraph STATE[\"VehicleApp members\"]\n";
  for (const auto& [name, m] : src.members)
    if (shown.count(node_id(name)))
      out += "    " + node_id(name) + (m.component ? "[\"" : "[(\"") + name + " " + m.type +
             (m.component ? "\"]\n" : "\")]\n");
  out += "  end\n";
  for (const auto& e : edges) {
    const std::string label = e.label.empty() ? "" : "|\"" + e.label + "\"|";
    const char* arrow = e.arrow == Arrow::Holds ? " -.->" : e.arrow == Arrow::Both ? " <-->" : " -->";
    out += "  " + e.from + arrow + label + " " + e.to + "\n";
  }
  return out;
}

// --- the check ------------------------------------------------------------------------------
// The lines between `<!-- app_doc:<name> begin` and `<!-- app_doc:<name> end -->`, with the
// (1-based) number of the first.
std::vector<std::string> block(const std::vector<std::string>& doc, const std::string& name, std::size_t& first) {
  const std::string begin = "<!-- app_doc:" + name + " begin", end = "<!-- app_doc:" + name + " end -->";
  for (std::size_t i = 0; i < doc.size(); ++i) {
    if (doc[i].rfind(begin, 0) != 0) continue;
    for (std::size_t j = i + 1; j < doc.size(); ++j)
      if (doc[j].rfind(end, 0) == 0) {
        first = i + 2;
        return {doc.begin() + static_cast<long>(i) + 1, doc.begin() + static_cast<long>(j)};
      }
    throw Error{"no `" + end + "` after line " + std::to_string(i + 1)};
  }
  throw Error{"no `" + begin + "` block"};
}

// Table rows are compared on the code's columns; the document may add columns after them.
int check_table(const std::string& doc_path, const std::vector<std::string>& doc) {
  std::size_t first = 0;
  const std::vector<std::string> lines = block(doc, "table", first);
  const std::vector<std::string> want = split_lines(table_markdown());
  int bad = 0;
  for (std::size_t i = 0; i < want.size() || i < lines.size(); ++i) {
    const std::string& w = i < want.size() ? want[i] : std::string("(nothing)");
    const std::string& d = i < lines.size() ? lines[i] : std::string("(end of block)");
    bool same = d == w;
    if (!same && w.rfind("|", 0) == 0 && d.rfind("|", 0) == 0) {
      const auto wc = cells_of(w);
      auto dc = cells_of(d);
      same = w.rfind("|---", 0) == 0
                 ? d.rfind(w.substr(0, w.size() - 1), 0) == 0
                 : dc.size() >= kCodeColumns && std::vector<std::string>(dc.begin(), dc.begin() + kCodeColumns) == wc;
    }
    if (same) continue;
    std::printf(
        "%s:%zu: task table row differs from the code (firmware/app/vehicle_app.hpp kTaskTable)\n  doc:  %s\n  code: "
        "%s\n",
        doc_path.c_str(), first + i, d.c_str(), w.c_str());
    ++bad;
  }
  return bad;
}

int check_flow(const std::string& doc_path, const std::vector<std::string>& doc, const std::string& app_dir) {
  std::size_t first = 0;
  const std::vector<std::string> lines = block(doc, "flow", first);
  std::vector<std::string> want = split_lines(flow_mermaid(app_dir));
  want.insert(want.begin(), "```mermaid");
  want.push_back("```");
  for (std::size_t i = 0; i < want.size() || i < lines.size(); ++i) {
    const std::string w = i < want.size() ? want[i] : "(nothing)";
    const std::string d = i < lines.size() ? lines[i] : "(end of block)";
    if (w == d) continue;
    std::printf(
        "%s:%zu: data-flow diagram differs from the code (regenerate: app_doc flow firmware/app)\n  doc:  %s\n  code: "
        "%s\n",
        doc_path.c_str(), first + i, d.c_str(), w.c_str());
    return 1;
  }
  return 0;
}

int usage() {
  std::fprintf(stderr, "usage: app_doc table | flow <firmware/app> | check <docs/app.md> <firmware/app>\n");
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  const std::vector<std::string> args(argv + 1, argv + argc);
  try {
    if (args.size() == 1 && args[0] == "table") {
      std::fputs(table_markdown().c_str(), stdout);
      return 0;
    }
    if (args.size() == 2 && args[0] == "flow") {
      std::printf("```mermaid\n%s```\n", flow_mermaid(args[1]).c_str());
      return 0;
    }
    if (args.size() == 3 && args[0] == "check") {
      const std::vector<std::string> doc = split_lines(read_file(args[1]));
      const int bad = check_table(args[1], doc) + check_flow(args[1], doc, args[2]);
      if (bad == 0) std::printf("%s: task table and data-flow diagram match the code\n", args[1].c_str());
      return bad == 0 ? 0 : 1;
    }
  } catch (const Error& e) {
    std::fprintf(stderr, "app_doc: %s\n", e.what.c_str());
    return 1;
  }
  return usage();
}
