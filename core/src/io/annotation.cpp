#include "hs/io/annotation.hpp"

#include "hs/common/error.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>

namespace hs {

namespace {

// "person_near: 2.4 m" -> "person_near"
std::string cause_token(const std::string& cause) { return cause.substr(0, cause.find(':')); }

std::string field(const std::optional<Seconds>& t) {
  if (!t) return "";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f", *t);
  return buf;
}

}  // namespace

std::vector<HandoverAnnotation> annotate(const std::vector<RecordedDecision>& decisions) {
  std::vector<HandoverAnnotation> out;
  std::optional<HandoverAnnotation> open;
  std::optional<Seconds> approach;  // the last idle -> approach, for a handover not yet begun
  const auto close = [&](const std::string& outcome, std::optional<Seconds> end) {
    if (!open) return;
    open->end = end;
    if (open->outcome.empty()) open->outcome = outcome;
    open->index = static_cast<int>(out.size()) + 1;
    out.push_back(*open);
    open.reset();
  };
  for (const RecordedDecision& d : decisions) {
    if (d.from.empty()) continue;  // a transfer trigger: the transition into transfer names it too
    const std::string cause = cause_token(d.cause);
    if (d.to == "approach" && d.from == "idle") approach = d.t;
    if (d.to == "base_reach" && !open) {
      open = HandoverAnnotation{};
      open->approach = approach;
      open->reach = d.t;
      open->reach_cause = cause;
    }
    if (!open) {
      if (d.to == "idle") approach.reset();
      continue;
    }
    if (d.to == "adapt" && d.from == "base_reach" && !open->adapt) open->adapt = d.t;
    if (d.to == "adapt" && d.from == "transfer") ++open->regrasps;
    if (d.to == "transfer" && !open->transfer) {
      open->transfer = d.t;
      open->trigger = cause;
    }
    if (d.to == "retreat" && !open->retreat) {
      open->retreat = d.t;
      if (d.from == "transfer") {
        open->transfer_cause = cause;
        if (cause == "released" || cause == "verified") open->outcome = "success";
      }
    }
    if (d.to == "stopped" && open->outcome.empty()) open->outcome = "stopped";
    if (d.to == "held" && open->outcome.empty()) open->outcome = "held";
    if (d.to == "idle") {
      close("aborted", d.t);
      approach.reset();
    }
  }
  close("open", std::nullopt);
  return out;
}

void write_annotation_csv(const std::filesystem::path& file, const std::vector<HandoverAnnotation>& handovers) {
  std::ofstream out(file);
  if (!out) throw InputError({file.string()}, "cannot write the annotation");
  out << "handover,outcome,approach_s,reach_s,adapt_s,transfer_s,retreat_s,idle_s,reaction_time_s,reach_time_s,"
         "transfer_time_s,retreat_time_s,reach_cause,trigger,transfer_cause,regrasps\n";
  for (const auto& h : handovers)
    out << h.index << ',' << h.outcome << ',' << field(h.approach) << ',' << field(h.reach) << ',' << field(h.adapt)
        << ',' << field(h.transfer) << ',' << field(h.retreat) << ',' << field(h.end) << ','
        << field(h.reaction_time()) << ',' << field(h.reach_time()) << ',' << field(h.transfer_time()) << ','
        << field(h.retreat_time()) << ',' << h.reach_cause << ',' << h.trigger << ',' << h.transfer_cause << ','
        << h.regrasps << '\n';
  if (!out) throw InputError({file.string()}, "cannot write the annotation");
}

std::vector<HandoverComparison> compare_handovers(const std::vector<HandoverAnnotation>& recorded,
                                                  const std::vector<HandoverAnnotation>& rerun,
                                                  const std::vector<bool>& robot_gives,
                                                  const std::vector<std::optional<Seconds>>& first_contact) {
  std::vector<HandoverComparison> out;
  for (std::size_t i = 0; i < recorded.size(); ++i) {
    const HandoverAnnotation& r = recorded[i];
    HandoverComparison c;
    c.recorded = r;
    // the re-run handover whose reach began inside this one's stretch (closest to its reach)
    const Seconds from = r.approach.value_or(*r.reach), to = r.end.value_or(1e300);
    double best = 1e300;
    for (const auto& h : rerun) {
      if (!h.reach || *h.reach < from - 1e-9 || *h.reach > to + 1e-9) continue;
      const double d = std::abs(*h.reach - *r.reach);
      if (d < best) {
        best = d;
        c.rerun = h;
      }
    }
    if (!c.rerun) {
      c.differences.push_back("no reach in the re-run");
      out.push_back(std::move(c));
      continue;
    }
    const HandoverAnnotation& n = *c.rerun;
    const auto compare_time = [&](const char* phase, const std::optional<Seconds>& a, const std::optional<Seconds>& b) {
      if (!a && !b) return;
      if (a && !b) {
        c.differences.push_back(std::string(phase) + " never entered in the re-run");
      } else if (!a && b) {
        c.differences.push_back(std::string(phase) + " entered only in the re-run, at " + field(b) + " s");
      } else if (std::abs(*a - *b) > 1e-9) {
        const double d = *b - *a;
        c.differences.push_back(std::string(phase) + " " + field(std::abs(d)) + " s " + (d < 0 ? "earlier" : "later"));
      }
    };
    compare_time("reach", r.reach, n.reach);
    compare_time("adapt", r.adapt, n.adapt);
    compare_time("transfer", r.transfer, n.transfer);
    compare_time("retreat", r.retreat, n.retreat);
    if (r.trigger != n.trigger && !r.trigger.empty() && !n.trigger.empty())
      c.differences.push_back("trigger " + r.trigger + " -> " + n.trigger);
    if (r.regrasps != n.regrasps)
      c.differences.push_back("regrasps " + std::to_string(r.regrasps) + " -> " + std::to_string(n.regrasps));
    if (r.outcome != n.outcome) c.differences.push_back("outcome " + r.outcome + " -> " + n.outcome);
    if (r.transfer && n.transfer) c.trigger_shift = *n.transfer - *r.transfer;
    const bool gives = i < robot_gives.size() && robot_gives[i];
    if (gives && n.transfer) {
      const std::optional<Seconds> contact = i < first_contact.size() && first_contact[i] ? first_contact[i] : r.transfer;
      if (contact && *n.transfer < *contact - 1e-9) {
        c.premature_release = true;
        c.differences.push_back("premature release: " + field(*contact - *n.transfer) + " s before the person held the object");
      }
    }
    c.same = c.differences.empty();
    out.push_back(std::move(c));
  }
  return out;
}

}  // namespace hs
