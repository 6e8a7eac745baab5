#include "skill/knowledge_acquisition.hpp"

#include "skill/primitives.hpp"

namespace ftskill::skill {

Status KnowledgeAcquisition::start(const KnowledgeAcquisitionSettings& a, std::uint64_t now_us) {
  if (a.offset_um <= 0 || a.offset_mdeg <= 0 || a.descent_step_um <= 0 || a.max_descent_steps == 0 ||
      a.record_merit_milli == 0 || a.guard_merit_milli < a.record_merit_milli) {
    return Status::kInvalidArgument;
  }
  settings_ = a;
  index_ = 0;
  started_us_ = now_us;
  return Status::kOk;
}

AcquisitionCommand KnowledgeAcquisition::motion(MotionPrimitive p, std::int32_t amount, MotionPurpose purpose) const {
  AcquisitionCommand c;
  c.kind = AcquisitionCommand::Kind::kMotion;
  c.primitive = p;
  c.amount = amount;
  c.purpose = purpose;
  return c;
}

AcquisitionCommand KnowledgeAcquisition::begin() {
  AcquisitionCommand c;
  if (index_ >= kMotionPrimitiveCount) {
    c.kind = AcquisitionCommand::Kind::kFinished;
    return c;
  }
  const auto p = static_cast<MotionPrimitive>(index_);
  descent_steps_ = 0;
  offset_made_ = false;
  if (p == MotionPrimitive::kZMinus) {
    step_ = Step::kFreeSpace;  // the Z- pair is the free-space pattern: nothing pushes
    return c;
  }
  if (p == MotionPrimitive::kZPlus) {
    step_ = Step::kDescend;  // straight down at the centre until the parts press along Z
    return c;
  }
  step_ = Step::kOffset;
  offset_made_ = true;
  return motion(opposite(p), is_rotation(p) ? settings_.offset_mdeg : settings_.offset_um,
                MotionPurpose::kAcquisitionOffset);
}

AcquisitionDecision KnowledgeAcquisition::on_measurement(std::uint32_t merit_milli, bool guard_hit) {
  AcquisitionDecision d;
  switch (step_) {
    case Step::kFreeSpace:
      d.record = true;
      d.recorded = static_cast<MotionPrimitive>(index_);
      ++index_;
      d.next = begin();
      return d;
    case Step::kOffset:
      step_ = Step::kDescend;
      d.next = descend_or_record(merit_milli, guard_hit, d);
      return d;
    case Step::kDescend: d.next = descend_or_record(merit_milli, guard_hit, d); return d;
    case Step::kRetreat: d.next = retreat_or_return(d); return d;
    case Step::kReturn: d.next = next_primitive(d); return d;
  }
  return d;
}

AcquisitionCommand KnowledgeAcquisition::descend_or_record(std::uint32_t merit_milli, bool guard_hit,
                                                           AcquisitionDecision& d) {
  const bool contact = merit_milli >= settings_.record_merit_milli || guard_hit;
  if (!contact) {
    if (descent_steps_ >= settings_.max_descent_steps) {
      AcquisitionCommand c;
      c.kind = AcquisitionCommand::Kind::kNoContact;
      return c;
    }
    ++descent_steps_;
    return motion(MotionPrimitive::kZMinus, settings_.descent_step_um, MotionPurpose::kAcquisitionDescent);
  }
  d.record = true;
  d.recorded = static_cast<MotionPrimitive>(index_);
  step_ = Step::kRetreat;
  if (descent_steps_ > 0) {
    return motion(MotionPrimitive::kZPlus, static_cast<std::int32_t>(descent_steps_) * settings_.descent_step_um,
                  MotionPurpose::kAcquisitionRetreat);
  }
  return retreat_or_return(d);
}

AcquisitionCommand KnowledgeAcquisition::retreat_or_return(AcquisitionDecision& d) {
  step_ = Step::kReturn;
  if (offset_made_) {
    const auto p = static_cast<MotionPrimitive>(index_);
    return motion(p, is_rotation(p) ? settings_.offset_mdeg : settings_.offset_um, MotionPurpose::kAcquisitionReturn);
  }
  return next_primitive(d);
}

AcquisitionCommand KnowledgeAcquisition::next_primitive(AcquisitionDecision& d) {
  d.returned = true;
  ++index_;
  return begin();
}

}  // namespace ftskill::skill
