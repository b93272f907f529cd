#!/usr/bin/env python3
"""Mutation testing and coverage of the actuator unit's safety core.

Each mutant of MUTANTS (a flipped comparison, a dropped condition, a
changed constant, a swapped branch) is applied, one at a time, to a copy of
actuator_unit/safety/src; the safety unit tests (test_fail_safe.cpp,
test_e2e_check.cpp) are rebuilt against it and run. A mutant the tests pass
survived: the run fails, naming it, unless it is listed in EQUIVALENT with
the reason no test can tell it from the original. The sources in the tree
are never touched. First the unmutated core's line and branch coverage
(gcov) is printed; a line the tests never run fails the run unless
UNREACHED explains it.

usage: mutate_safety.py SOURCE_ROOT DBC_GEN_DIR WORK_DIR [--cxx c++]
"""

import argparse
import gzip
import json
import pathlib
import shutil
import subprocess
import sys

FS = "fail_safe.cpp"
E2E = "e2e_check.cpp"
VF = "vehicle_frames.cpp"

# (file, the original text, the mutant's text, what the mutant does)
MUTANTS = [
    (FS, "c.accel_mps2 > lim.accel_max_mps2", "c.accel_mps2 < lim.accel_max_mps2", "flip: envelope's upper bound"),
    (FS, "c.accel_mps2 < lim.accel_min_mps2 ||", "", "drop: envelope's lower bound"),
    (FS, " ||\n      std::fabs(c.curvature_1pm) > lim.curvature_abs_max_1pm", "", "drop: curvature envelope"),
    (FS, "!std::isfinite(c.accel_mps2) || ", "", "drop: NaN acceleration"),
    (FS, "now_ns - c.source_stamp_ns > lim.stale_stamp_ns", "now_ns - c.source_stamp_ns < lim.stale_stamp_ns",
     "flip: stale stamp"),
    (FS, "c.source_stamp_ns - now_ns > lim.future_stamp_ns", "c.source_stamp_ns - now_ns > 10 * lim.future_stamp_ns",
     "constant: future stamp bound"),
    (FS, "c.source_stamp_ns <= last.stamp_ns", "c.source_stamp_ns < last.stamp_ns", "flip: monotonic stamp"),
    (FS, "  if (!c.from_planner_source) return Reason::kCommandUnexpectedSource;\n", "", "drop: the command's source"),
    (FS, "c.sequence > last.sequence &&", "c.sequence >= last.sequence &&", "flip: a repeated sequence number"),
    (FS, "c.sequence - last.sequence <= lim.command_max_delta_sequence",
     "c.sequence - last.sequence < lim.command_max_delta_sequence", "flip: the largest sequence step"),
    (FS, "if (transport != Reason::kNone) last_command_error_ = transport;", "", "drop: an invalid command's reason"),
    (FS, "case E2eState::kInit: return Reason::kCommandNotYetValid;", "case E2eState::kInit: return Reason::kNone;",
     "drop: a command check not yet valid"),
    (FS, "command_check_.error_count() > 0", "command_check_.error_count() > 1", "constant: tolerated command errors"),
    (FS, "if (in.dds_deadline_missed) return Reason::kDeadlineMissed;", "", "drop: DDS deadline"),
    (FS, "in.now_ns - last_command_ns > lim.command_timeout_ns", "in.now_ns - last_command_ns > 2 * lim.command_timeout_ns",
     "constant: command timeout"),
    (FS, "in.now_ns - in.last_heartbeat_ns > lim.heartbeat_timeout_ns",
     "in.now_ns - in.last_heartbeat_ns < lim.heartbeat_timeout_ns", "flip: heartbeat timeout"),
    (FS, "  if (r.good == 0 && last_good_ns >= 0 && now_ns - last_good_ns > timeout_ns)\n"
         "    return {E2eStatus::kError, Reason::kCanReceiveTimeout};\n", "", "drop: receive timeout before frame errors"),
    (FS, "if (r.bad_counter > 0) return {E2eStatus::kError, Reason::kCanBadCounter};", "", "drop: bad counter"),
    (FS, "if (r.good > 0) return {E2eStatus::kOk, Reason::kNone};", "", "drop: a good frame is OK"),
    (FS, "    if (c.error == Reason::kCanReceiveTimeout) {\n"
         "      // A missing message is a fault at once: its values are as old as the timeout.\n"
         "      if (fault == Reason::kNone) fault = c.error;\n"
         "    } else if (state == E2eState::kValid) {", "    if (state == E2eState::kValid) {",
     "drop: a timeout is a fault at once"),
    (FS, "can_checks_[i].error_count() > 0", "can_checks_[i].error_count() > 1", "constant: tolerated errors"),
    (FS, "fault = state == E2eState::kInvalid ? last_error_[i] : Reason::kCanNotYetValid;",
     "fault = Reason::kCanNotYetValid;", "swap: the reason of an invalid check"),
    (FS, "if (r.last_good_ns >= 0) last_good_ns_[i] = r.last_good_ns;", "", "drop: last good frame's time"),
    (FS, "now_ns - last_good_ns_[i] <= timeout_ns(CanMessage::kVehicleDynamics)",
     "now_ns - last_good_ns_[i] >= timeout_ns(CanMessage::kVehicleDynamics)", "flip: sensors trusted within timeout"),
    (FS, "if (speed_mps < limits_.standstill_speed_mps) return 0.0;",
     "if (speed_mps > limits_.standstill_speed_mps) return 0.0;", "flip: the wheel held straight at standstill"),
    (FS, "std::max(limits_.speed_disagreement_mps,", "std::min(limits_.speed_disagreement_mps,",
     "swap: speed disagreement bound"),
    (FS, "    speeds_apart_since_ns_ = -1;\n    return Reason::kNone;", "    return Reason::kNone;",
     "drop: speed window reset"),
    (FS, ">= limits_.speed_disagreement_window_ns", "> limits_.speed_disagreement_window_ns",
     "flip: speed window boundary"),
    (FS, "status_.command_accepted = transport == Reason::kNone;", "status_.command_accepted = true;",
     "drop: acceptance needs a passed check"),
    (FS, "if (not_ready == Reason::kNone) go(SafetyState::kReady", "if (fault == Reason::kNone) go(SafetyState::kReady",
     "drop: clean checks to become READY"),
    (FS, "(in.engage_request || auto_engage) && !in.brake_pedal", "(in.engage_request || auto_engage)",
     "drop: engage refused while braking"),
    (FS, "        engaged_before_ = true;\n", "", "drop: auto-engage only the first time"),
    (FS, "const bool auto_engage = auto_engage_ == AutoEngage::kFirstOnly && !engaged_before_;",
     "const bool auto_engage = auto_engage_ == AutoEngage::kFirstOnly;", "drop: auto-engage only the first time (2)"),
    (FS, "in.reset_request && in.vehicle_speed_mps < limits_.standstill_speed_mps",
     "in.reset_request && in.vehicle_speed_mps > limits_.standstill_speed_mps", "flip: reset at standstill only"),
    (FS, "if (in.reset_request && !in.brake_pedal) go(SafetyState::kInit", "if (in.reset_request) go(SafetyState::kInit",
     "drop: no reset from MANUAL while braking"),
    (FS, "if (next == SafetyState::kFailsafe && sensor_fault) feedback_trusted_ = false;",
     "if (next == SafetyState::kFailsafe) feedback_trusted_ = false;", "drop: only sensor faults withdraw trust"),
    (FS, "    feedback_trusted_ = true;\n", "", "drop: reset restores trust"),
    (FS, "    accepted_ = {};", "", "drop: a reset starts a new command stream"),
    (FS, "static_cast<int>(r) <= static_cast<int>(Reason::kVehicleActuatorFault)",
     "static_cast<int>(r) < static_cast<int>(Reason::kVehicleActuatorFault)", "flip: is_fault's last fault"),
    (FS, "speed_mps > 0.05", "speed_mps < 0.05", "flip: near-standstill ease-off"),
    (FS, "std::clamp(target_mps2 - accel_mps2_, -max_step, max_step)",
     "std::clamp(target_mps2 - accel_mps2_, -2 * max_step, 2 * max_step)", "constant: jerk bound"),
    (FS, "speed_estimate_mps_ = std::max(0.0, speed_estimate_mps_ + a * dt_s);",
     "speed_estimate_mps_ = speed_estimate_mps_ + a * dt_s;", "drop: estimate floored at standstill"),
    (FS, "std::fabs(offset_m) > limits_.off_centre_m ? limits_.off_centre_decel_mps2 : limits_.decel_mps2",
     "limits_.decel_mps2", "drop: the gentler stop off the lane's centre"),
    (FS, "const double k_heading = 2.0 / length_m;", "const double k_heading = 0.5 / length_m;",
     "constant: the steering's heading damping"),
    (FS, "  place_.offset_m += speed_mps * std::sin(place_.heading_error_rad) * dt_s;\n", "",
     "drop: the offset's dead reckoning"),
    (FS, " - speed_mps * place_.road_curvature_1pm", "", "drop: the road's curvature in the heading"),
    (FS, "limits_.lateral_accel_max_mps2 / std::max(speed_mps * speed_mps, 1e-3)", "limits_.curvature_abs_max_1pm",
     "drop: the stop's lateral acceleration bound"),
    (E2E, "    ok_ -= leaving == E2eStatus::kOk ? 1 : 0;\n", "", "drop: OK leaves the window"),
    (E2E, "    errors_ -= leaving == E2eStatus::kError ? 1 : 0;\n", "", "drop: an error leaves the window"),
    (E2E, "next_ = (next_ + 1) % limits_.window;", "next_ = (next_ + 1) % kE2eMaxWindow;", "constant: the window"),
    (E2E, "if (status != E2eStatus::kOk) return state_;", "if (status == E2eStatus::kNoNewData) return state_;",
     "swap: what starts a check"),
    (E2E, "if (errors_ > limits_.max_error_init) {", "if (errors_ >= limits_.max_error_init) {",
     "flip: errors while starting"),
    (E2E, "if (!within(limits_.min_ok_valid, limits_.max_error_valid)) state_", "if (false) state_",
     "drop: VALID to INVALID"),
    (E2E, "} else if (within(limits_.min_ok_invalid, limits_.max_error_invalid)) {",
     "} else if (ok_ >= limits_.min_ok_invalid) {", "drop: errors must leave the window to recover"),
    (E2E, "return ok_ >= min_ok && errors_ <= max_error;", "return ok_ >= min_ok && errors_ < max_error;",
     "flip: the error limit"),
    (E2E, "return ok_ >= min_ok && errors_ <= max_error;", "return ok_ > min_ok && errors_ <= max_error;",
     "flip: the OK minimum"),
    (E2E, "if (count < 0 || count > l.window) {", "if (count < 0 || count > l.window + 1) {",
     "constant: a count beyond the window"),
    (E2E, "if (l.min_ok_init < 1 || l.min_ok_invalid < 1)", "if (l.min_ok_invalid < 1)", "drop: min_ok_init at least 1"),
    (VF, "return delta >= 1 && delta <= max_delta_counter_;", "return delta >= 0 && delta <= max_delta_counter_;",
     "flip: a repeated counter"),
    (VF, "return delta >= 1 && delta <= max_delta_counter_;", "return delta >= 1 && delta < max_delta_counter_;",
     "flip: one lost frame"),
    (VF, "  last = counter;\n", "", "drop: the counter's last value"),
    (VF, "  into = decoded;\n", "", "drop: a good frame's values"),
    (VF, "  receipt.last_good_ns = receive_ns;\n", "", "drop: a good frame's time"),
    (VF, "  receipts_ = FrameReceipts{};\n", "", "drop: a fresh receipt each step"),
    (VF, "      if (good) feedback_.dynamics_ns = receive_ns;\n", "", "drop: the dynamics frame's time"),
    (VF, "      feedback_.wheels_seen = feedback_.wheels_seen || good;",
     "      feedback_.wheels_seen = true;", "swap: wheels seen only on a good frame"),
    (VF, "(good && feedback_.steer.actuator_fault)", "(feedback_.steer.actuator_fault)",
     "drop: the fault of a good frame only"),
]

# Mutants no test can tell from the original, each with its reason.
EQUIVALENT = {}

# Source lines the tests cannot run, each with its reason.
UNREACHED = {
    'return "?";': "the fallback after a switch over every enumerator (-Wswitch keeps it complete)",
    "return 0;": "the fallback after a switch over every CanMessage (-Wswitch keeps it complete)",
}

# Branches the tests cannot take, keyed by the start of their line's text,
# each with its reason. Branches only an exception takes (an allocation
# failing) are counted apart, not listed.
UNTAKEN = {
    "switch (": "the edge past every case of a switch over an enum: every case is taken (SafetyNames, the "
                "transition sweep), and -Wswitch keeps the cases complete",
}

SOURCES = [FS, E2E, VF]
TESTS = ["test_fail_safe.cpp", "test_e2e_check.cpp"]
# The tests read their limits from the shipped actuator.yaml through the node's reader.
LIBS = ["-lgtest", "-lgtest_main", "-lyaml-cpp", "-pthread"]


def compile_object(cxx, flags, source, obj):
    subprocess.run([cxx, *flags, "-c", str(source), "-o", str(obj)], check=True)


def build_and_run(cxx, objects, work):
    for test in TESTS:
        exe = work / test.replace(".cpp", "")
        link = subprocess.run([cxx, *objects, str(work / (test + ".o")), *LIBS, "-o", str(exe)],
                              capture_output=True, text=True)
        if link.returncode != 0:
            return "does not build"
        run = subprocess.run([str(exe), "--gtest_brief=1"], capture_output=True, text=True, timeout=120)
        if run.returncode != 0:
            return "killed"
    return "survived"


def coverage(cxx, flags, src, fixed, work):
    """Runs the tests on a --coverage build; returns the unexplained lines never run."""
    cov = work / "coverage"
    cov.mkdir()
    objects = []
    for s in SOURCES:
        objects.append(str(cov / (s + ".o")))
        compile_object(cxx, flags + ["--coverage"], src / s, objects[-1])
    for test in TESTS:
        exe = cov / test.replace(".cpp", "")
        subprocess.run([cxx, "--coverage", *objects, *fixed, str(work / (test + ".o")), *LIBS, "-o", str(exe)],
                       check=True)
        subprocess.run([str(exe), "--gtest_brief=1"], check=True, capture_output=True)
    report = subprocess.run(["gcov", "-b", *objects], cwd=cov, capture_output=True, text=True, check=True).stdout
    unexplained = []
    for s in SOURCES:
        block = report.split(f"File '{src / s}'")[1].split("File '")[0]
        figures = [line for line in block.splitlines() if line.startswith(("Lines executed", "Taken at least"))]
        print(f"coverage of {s}: " + "; branches ".join(figures).replace("Taken at least once:", "taken "))
        # A template's lines appear once merged and once per instantiation: run if run anywhere.
        run, unrun, texts = set(), set(), {}
        for line in (cov / (s + ".gcov")).read_text().splitlines():
            parts = line.split(":", 2)
            if len(parts) < 3 or not parts[1].strip().isdigit():
                continue
            number, count = int(parts[1]), parts[0].strip()
            texts[number] = parts[2].strip()
            if count == "#####":
                unrun.add(number)
            elif count[:1].isdigit():
                run.add(number)
        unexplained += [f"{s}:{n}: {texts[n]}" for n in sorted(unrun - run) if texts[n] not in UNREACHED]
    for text, reason in UNREACHED.items():
        print(f"  never run, explained: {text} ({reason})")
    return unexplained + untaken_branches(cov, src)


def untaken_branches(cov, src):
    """Names every branch of the safety core no test takes (gcov's JSON: a
    branch of a template counts as taken if any instantiation takes it);
    returns those UNTAKEN does not explain."""
    subprocess.run(["gcov", "-j", "-b", *[s + ".gcno" for s in SOURCES]], cwd=cov, capture_output=True, check=True)
    unexplained = []
    for s in SOURCES:
        report = json.load(gzip.open(cov / (s + ".gcov.json.gz")))
        taken, exceptional, texts = {}, 0, (src / s).read_text().splitlines()
        for f in report["files"]:
            if not f["file"].endswith(s):
                continue
            for line in f["lines"]:
                for k, b in enumerate(line.get("branches", [])):
                    if b["throw"]:
                        exceptional += b["count"] == 0
                        continue
                    key = (line["line_number"], k)
                    taken[key] = taken.get(key, False) or b["count"] > 0
        untaken = sorted(key for key, was in taken.items() if not was)
        print(f"branches of {s}: {len(taken) - len(untaken)} of {len(taken)} taken; {exceptional} untaken only an "
              "exception would take")
        for number, k in untaken:
            text = texts[number - 1].strip()
            reason = next((r for start, r in UNTAKEN.items() if text.startswith(start)), None)
            print(f"  untaken: {s}:{number} branch {k}: {text}" + (f" ({reason})" if reason else " (UNEXPLAINED)"))
            if reason is None:
                unexplained.append(f"{s}:{number}: branch {k} of {text}")
    return unexplained


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("source_root", type=pathlib.Path)
    ap.add_argument("dbc_gen_dir", type=pathlib.Path)
    ap.add_argument("work_dir", type=pathlib.Path)
    ap.add_argument("--cxx", default="c++")
    args = ap.parse_args()
    root, work = args.source_root, args.work_dir
    src = root / "actuator_unit/safety/src"
    shutil.rmtree(work, ignore_errors=True)
    work.mkdir(parents=True)
    flags = ["-std=c++17", "-O0", "-w", f"-I{root}/actuator_unit/safety/include", f"-I{root}/common/can/include",
             f"-I{root}/common/core/include", f"-I{args.dbc_gen_dir}", f"-I{root}/actuator_unit/node/include",
             f"-I{root}/actuator_unit/control/include", f"-I{root}/common/config/include",
             f'-DVIL_DEPLOY_DIR="{root}/deploy"']
    fixed = []
    for name, source in [("vil_dbc", args.dbc_gen_dir / "vil_dbc.cpp"),
                         ("signal_codec", root / "common/can/src/signal_codec.cpp"),
                         ("actuator_config", root / "actuator_unit/node/src/actuator_config.cpp"),
                         ("config_reader", root / "common/config/src/config_reader.cpp")]:
        fixed.append(str(work / (name + ".o")))
        compile_object(args.cxx, flags, source, fixed[-1])
    for test in TESTS:
        compile_object(args.cxx, flags, root / "tests/unit" / test, work / (test + ".o"))
    originals = {s: (src / s).read_text() for s in SOURCES}
    for s in SOURCES:
        compile_object(args.cxx, flags, src / s, work / (s + ".o"))
    baseline = build_and_run(args.cxx, fixed + [str(work / (s + ".o")) for s in SOURCES], work)
    if baseline != "survived":
        print(f"mutation: the unmutated safety core does not pass its tests ({baseline})")
        return 1
    unexplained = coverage(args.cxx, flags, src, fixed, work)
    survivors, killed = [], 0
    for file, original, mutant, what in MUTANTS:
        text = originals[file]
        if text.count(original) != 1:
            print(f"mutation: '{what}': its original text occurs {text.count(original)} times in {file}")
            return 1
        mutated = work / ("mutant_" + file)
        mutated.write_text(text.replace(original, mutant))
        obj = work / ("mutant_" + file + ".o")
        try:
            compile_object(args.cxx, flags, mutated, obj)
        except subprocess.CalledProcessError:
            print(f"mutation: '{what}' does not compile: fix the mutant")
            return 1
        objects = fixed + [str(obj) if s == file else str(work / (s + ".o")) for s in SOURCES]
        outcome = build_and_run(args.cxx, objects, work)
        print(f"  {outcome:9s} {file}: {what}")
        if outcome == "killed":
            killed += 1
        elif what not in EQUIVALENT:
            survivors.append(f"{file}: {what}")
    equivalent = sum(1 for m in MUTANTS if m[3] in EQUIVALENT)
    score = killed / (len(MUTANTS) - equivalent)
    print(f"mutation score of the safety core: {killed} of {len(MUTANTS) - equivalent} killed ({100 * score:.0f} %), "
          f"{equivalent} equivalent (listed with their reasons)")
    for name, reason in EQUIVALENT.items():
        print(f"  equivalent: {name}: {reason}")
    if unexplained:
        print("lines no test runs, branches no test takes (a test, or a reason in UNREACHED or UNTAKEN, is missing):")
        for line in unexplained:
            print("  " + line)
    if survivors:
        print("survivors (a test that tells them from the original is missing):")
        for s in survivors:
            print("  " + s)
    return 1 if survivors or unexplained else 0


if __name__ == "__main__":
    sys.exit(main())
