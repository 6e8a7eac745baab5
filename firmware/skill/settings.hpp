// firmware/skill/settings.hpp — the settings of the neural network controller and of the ACQ-PKB
// knowledge-base acquisition routine: per field its meaning, unit, valid range, default and effect.
//
// Units as in core/percept.hpp (mN, mN·m, merit x 1000, um, mdeg). The constructor of
// NeuralNetworkController checks the ranges marked "contract" (a violation goes to FTSKILL_EXPECT);
// start_acquisition() refuses KnowledgeAcquisitionSettings outside theirs with kInvalidArgument. Why each
// default is what it is, and what was measured with other values, is in docs/controller.md
// ("Why the settings are what they are").
#pragma once

#include <cstdint>

#include "core/unorm.hpp"

namespace ftskill::skill {

struct ControllerSettings {
  // --- Safety limits (seed 000 §3.2.1: 40 N for force and 20 N·dm for torque) ---
  // A percept with |f| >= force_limit_mN or |m| >= torque_limit_mNm (vector magnitudes) stops the
  // motion and enters error recovery. Any value; 0 trips on every percept.
  std::uint32_t force_limit_mN = 40000;
  std::uint32_t torque_limit_mNm = 2000;
  // F_limit of the seed's Fig. 2 on the merit figure: a percept at or above it is the error
  // recovery zone (stop, fault, wait for a reposition). Default 40,000 (F = 40).
  std::uint32_t merit_limit_milli = 40000;

  // --- Pattern-Motion Selection (seed 000 Eq. 1) ---
  // Learn when F_after < learn_ratio_permille / 1000 x F_before. Contract: 1..1000. Default 100 (the
  // seed's 0.1).
  std::uint16_t learn_ratio_permille = 100;
  // End condition: the insertion is finished after this many counted Z- motions (see
  // z_progress_merit_milli). Default 140 (the seed's). An InsertionRequest may override it.
  std::uint16_t end_z_minus_motions = 140;
  // A measurement with F at or above this is contact; below it the peg is in free space (the
  // controller descends and learns nothing). Default 1,000 (1 N).
  std::uint32_t contact_merit_milli = 1000;
  // Pattern-Motion Selection learns a pair only when F_before is at least this (the seed's
  // "minimum force value" of on-line learning, for which it gives no number). Default 1,000 (the
  // contact threshold); a cell sets it to KnowledgeAcquisitionSettings::record_merit_milli, the firmness its
  // knowledge base was recorded at.
  std::uint32_t learn_min_merit_milli = 1000;

  // --- Steps ---
  // Z- step of free space and of a predicted Z-, um. Contract: > 0. Default 100.
  std::int32_t insertion_step_um = 100;
  // Step of every other correction: translations in um, Rz in mdeg. Contract: > 0. Defaults 100
  // and 100 (0.1 mm, 0.1 deg; docs/conventions.md, "Motion steps").
  std::int32_t alignment_step_um = 100;
  std::int32_t alignment_step_mdeg = 100;

  // --- Measurement and supervision ---
  // A measurement after a motion: skip settle_samples percepts after the acknowledgement, then
  // average average_samples percepts. Contract: average_samples 1..64. Defaults 20 and 8.
  std::uint16_t settle_samples = 20;
  std::uint16_t average_samples = 8;
  // The robot must acknowledge a motion within this (us), else a kMotionTimeout fault. Default 2 s.
  std::uint32_t motion_timeout_us = 2000000;
  // More motions than this in one insertion is a kMotionBudget fault. Default 1,000.
  std::uint16_t max_insertion_motions = 1000;

  // --- End condition: counted Z- progress ---
  // A Z- counts towards end_z_minus_motions only when it moved the peg: the measurement after it
  // is free space, or its F rose by less than this over the measurement before it. A Z- the parts
  // absorbed is issued and reported (z_minus_motions) but not counted (z_minus_progress); a Z+
  // correction takes back what it lifted (alignment step / insertion step). Default 2,000 (2 N).
  std::uint32_t z_progress_merit_milli = 2000;

  // --- Recurrence guard (seed 000 §4.3: erratic motions do not recur) ---
  // true: a motion that would return the commanded pose (x, y, z, Rz) to one of the last
  // kRecurrenceWindow decisions since the last counted Z-, or a Z- right after one the parts
  // absorbed, is replaced by the first candidate that leads somewhere new: the rotation the
  // measured Mz asks for, the translation along the measured lateral force, the other rotation,
  // the eight translations in the seed's order (without a clear Mz the lateral force goes first).
  // false: the network's (or the rules') motion always goes out. Default true.
  bool rotate_on_recurrence = true;
  // A pattern component has a sign when it is more than this from 0.5. Default kUnormOne / 40
  // (0.025 of the pattern range).
  Unorm rotation_deadband = kUnormOne / 40;
  // No replacement turns the commanded Rz further than this (mdeg) from where the insertion
  // started. Default 3,000 (3 deg).
  std::int32_t max_recovery_rotation_mdeg = 3000;
  // true: after a recurrence chose the rotation Mz asks for, recalled translations become further
  // steps of that rotation while Mz keeps its sign (and within max_recovery_rotation_mdeg); a Z-,
  // a rotation, a counted Z- or Mz losing its sign ends the run. Default true.
  bool rotation_runs = true;
  // A rotation after which |Mz| grew by more than this (mN·m) did not turn the peg: the same
  // rotation is then not made again at the next decision (neither by a run, nor as a candidate,
  // nor from the network). Default 20.
  std::int32_t rotation_block_mNm = 20;

  // --- Rim search (chamferless rules only) ---
  // true: after a Z- that the parts absorbed, the peg stays pressed and is turned in alignment
  // steps, one direction (Rz-, or that of the last rotation) up to rim_search_span_mdeg from where
  // the search began, then the other; each measurement whose F is still within rim_release_milli
  // of the blocked press turns it once more. A larger drop, a counted Z-, free space, a limit or
  // both sweeps made end the search. Nothing decided during a search is learned. Default true.
  bool rim_search = true;
  std::int32_t rim_search_span_mdeg = 1200;  // mdeg, default 1.2 deg
  std::uint32_t rim_release_milli = 3000;    // merit x 1000, default 3 N
  // The search turns the peg only while Mx and My are within this of 0.5; a larger moment is the
  // side the peg overhangs, and the network's motion goes first. Default kUnormOne * 3 / 80
  // (0.0375 of the pattern range).
  Unorm rim_overhang = kUnormOne * 3 / 80;
  // true (with rim_search, chamferless only): a measurement in free space while the commanded
  // height is below the contact it left (the pressed depth: absorbed Z- steps less the Z+
  // corrections since) sends one Z+ by that depth instead of the free-space Z-, so the next
  // contact starts from the height of the last one. The end condition's depth is not changed.
  // The application saturates a step at 65,535 um. false: free space always descends. Default true.
  bool rim_take_back = true;

  // --- Switches ---
  bool fuzzy_fallback = true;  // when the network predicts nothing, ask the fuzzy rules
  bool online_learning = true; // false: recall only (the zones are still reported, SW never closes)
};

// The ACQ-PKB acquisition routine (knowledge_acquisition.hpp). start_acquisition() refuses, with
// kInvalidArgument, offset_um, offset_mdeg or descent_step_um <= 0, max_descent_steps 0,
// record_merit_milli 0, or guard_merit_milli < record_merit_milli.
struct KnowledgeAcquisitionSettings {
  std::int32_t offset_um = 1000;        // lateral offset from the centre, um (default 1 mm)
  std::int32_t offset_mdeg = 2000;      // Rz offset, mdeg (default 2 deg)
  std::int32_t descent_step_um = 100;   // Z- step of the guarded descent, um
  std::uint16_t max_descent_steps = 200;  // a descent without contact after this many: kNoContact
  // The descent presses until the settled merit reaches this, then records the pattern. Default
  // 8,000 (8 N: firm enough for the fuzzy rules to read "pos"/"neg").
  std::uint32_t record_merit_milli = 8000;
  // Force guard: a sample at or above this merit ends the descent at once (the pattern is recorded
  // then). Default 15,000, below F_limit.
  std::uint32_t guard_merit_milli = 15000;
  std::uint64_t timeout_us = 300000000; // the whole routine, us (default 300 s): kAcquisitionTimeout
};

}  // namespace ftskill::skill
