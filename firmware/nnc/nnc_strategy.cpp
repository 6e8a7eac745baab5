#include "nnc/nnc_strategy.hpp"

#include "core/bytes.hpp"
#include "kb/given_pkb.hpp"

namespace ftskill::nnc {

namespace {

MotionPhase phase_of(skill::MotionPurpose p) {
  switch (p) {
    case skill::MotionPurpose::kInsertion: return MotionPhase::kInsertion;
    case skill::MotionPurpose::kAlignment: return MotionPhase::kAlignment;
    case skill::MotionPurpose::kAcquisitionOffset:
    case skill::MotionPurpose::kAcquisitionDescent:
    case skill::MotionPurpose::kAcquisitionRetreat:
    case skill::MotionPurpose::kAcquisitionReturn: return MotionPhase::kExploration;
  }
  return MotionPhase::kRecovery;
}

Activity activity_of(skill::Mode m) {
  switch (m) {
    case skill::Mode::kIdle:
    case skill::Mode::kDone: return Activity::kIdle;
    case skill::Mode::kInsertion: return Activity::kInserting;
    case skill::Mode::kAcquisition: return Activity::kAcquiring;
    case skill::Mode::kErrorRecovery: return Activity::kStopped;
    case skill::Mode::kFault: return Activity::kFault;
  }
  return Activity::kFault;
}

skill::InsertionRequest insertion_request(const Command& c, std::int32_t insertion_step_um) {
  skill::InsertionRequest r;
  r.rules = c.option == 1 ? skill::RuleChoice::kChamfered
                          : (c.option == 2 ? skill::RuleChoice::kChamferless : skill::RuleChoice::kDetect);
  if (c.argument != 0) {
    const auto step = static_cast<std::uint32_t>(insertion_step_um);
    const std::uint32_t steps = (c.argument + step - 1) / step;
    r.end_z_minus_motions = static_cast<std::uint16_t>(steps > 65535u ? 65535u : steps);
  }
  return r;
}

}  // namespace

NncStrategy::NncStrategy(const NncConfig& config)
    : knowledge_acquisition_(config.knowledge_acquisition),
      chamfer_(config.chamfer),
      pretrain_epochs_(static_cast<std::uint8_t>(config.artmap.epochs > 255 ? 255 : config.artmap.epochs)),
      pretrain_given_pkb_(config.pretrain_given_pkb),
      network_(config.artmap),
      controller_(config.controller, network_seam_, rules_seam_, kb_seam_) {
  (void)classifier_.configure(config.fuzzy);  // invalid thresholds keep the defaults
}

// ---- the controller's seams ---------------------------------------------------------------------

// ARTb holds one class per primitive (class index = MotionPrimitive code). The seed's ARTb input is
// the 6-component motion vector with rho_b = 0.9, but on that vector a diagonal and its axis motion
// match at 11/12 = 0.917 >= 0.9 and would share one ARTb category (X+Y+ read as X+); one class per
// primitive is what "as selective as possible to cluster all different patterns" asks for.
MotionPrimitive NncStrategy::ArtmapNetwork::predict(const NormalisedWrench& p) {
  const artmap::Prediction r = network_.predict(p.v);
  if (!r.found() || !r.familiar || !is_valid_primitive(static_cast<std::uint8_t>(r.category_b))) {
    return MotionPrimitive::kNone;
  }
  return static_cast<MotionPrimitive>(r.category_b);
}

Status NncStrategy::ArtmapNetwork::learn(const NormalisedWrench& p, MotionPrimitive m) {
  if (!is_valid_primitive(static_cast<std::uint8_t>(m))) return Status::kInvalidArgument;
  return network_.learn_class(p.v, static_cast<std::uint16_t>(m));
}

MotionPrimitive NncStrategy::FuzzyRuleBook::classify(const NormalisedWrench& p, bool chamfered) {
  return classifier_.classify(p, chamfered ? fuzzy::RuleSet::kChamfered : fuzzy::RuleSet::kChamferless)
      .motion;
}

bool NncStrategy::FuzzyRuleBook::chamfered(const NormalisedWrench& p) {
  const fuzzy::ChamferDecision d = fuzzy::decide_chamfer(p, chamfer_);
  return !d.conclusive || d.rules == fuzzy::RuleSet::kChamfered;
}

Status NncStrategy::KnowledgeBaseSeam::store(const NormalisedWrench& p, MotionPrimitive m,
                                             skill::KnowledgeOrigin origin) {
  const Status s = kb_.add(p, m);
  if (ok(s) && origin == skill::KnowledgeOrigin::kEnhanced) kb_.set_origin(kb::Kind::kEnhanced, kb_.source());
  return s;
}

bool NncStrategy::KnowledgeBaseSeam::pair(std::size_t i, NormalisedWrench& p, MotionPrimitive& m) {
  if (i >= kb_.size()) return false;
  const kb::Entry& e = kb_.entry(i);
  p = e.pattern;
  m = e.motion;
  return true;
}

void NncStrategy::pretrain_from_kb() {
  skill::PretrainReport r;
  (void)skill::pretrain(network_seam_, kb_seam_, pretrain_epochs_, r);
  boot_.pretrained_pairs = r.learned;
}

// ---- Strategy -----------------------------------------------------------------------------------

bool NncStrategy::idle() const {
  const skill::Mode m = controller_.status().mode;
  return m == skill::Mode::kIdle || m == skill::Mode::kDone;
}

Status NncStrategy::on_command(const Command& c, std::uint64_t now_us) {
  switch (c.kind) {
    case CommandKind::kAcquire:
      if (!idle()) return Status::kRefused;
      kb_.clear();
      kb_.set_origin(kb::Kind::kAcquired, kb::Source::kChamferedRules);
      return controller_.start_acquisition(now_us, knowledge_acquisition_);
    case CommandKind::kStart:
      return controller_.start_insertion(now_us, insertion_request(c, controller_.settings().insertion_step_um));
    case CommandKind::kStop:
      controller_.stop(now_us);
      return Status::kOk;
    case CommandKind::kForget:
      if (!idle()) return Status::kRefused;
      kb_.clear();
      network_.clear();
      save_pending_ = true;
      return Status::kOk;
    case CommandKind::kResume:
      // Error recovery resumes; a latched fault clears; in any other mode there is nothing to leave.
      if (controller_.status().mode == skill::Mode::kErrorRecovery) return controller_.reposition_done(now_us);
      if (controller_.status().mode == skill::Mode::kFault) return controller_.clear_fault(now_us);
      return Status::kOk;
  }
  return Status::kInvalidArgument;
}

bool NncStrategy::take_request(Request& out) {
  if (save_pending_) {
    save_pending_ = false;
    out = Request{};
    out.kind = RequestKind::kSave;
    return true;
  }
  skill::Action a;
  if (!controller_.take_action(a)) return false;
  out = Request{};
  switch (a.kind) {
    case skill::ActionKind::kMotion:
      out.kind = RequestKind::kMotion;
      out.primitive = a.primitive;
      out.amount = a.amount;
      out.phase = phase_of(a.purpose);
      break;
    case skill::ActionKind::kStop:
      out.kind = RequestKind::kStop;
      out.fault = a.fault;
      break;
    case skill::ActionKind::kFault:
      out.kind = RequestKind::kFault;
      out.fault = a.fault;
      break;
    case skill::ActionKind::kLearned:
      out.kind = RequestKind::kSave;
      out.learned = true;
      break;
    case skill::ActionKind::kFinished:
      if (a.mode == skill::Mode::kAcquisition) after_acquisition();
      out.kind = RequestKind::kFinished;
      out.phase = a.mode == skill::Mode::kAcquisition ? MotionPhase::kExploration : MotionPhase::kInsertion;
      save_pending_ = true;
      break;
  }
  return true;
}

void NncStrategy::after_acquisition() {
  // The acquired base replaces what the network knew (seed 000 §4.2.2 -> §3: the NNC starts
  // from the ACQ-PKB), pre-trained for the configured epochs.
  kb_.set_origin(kb::Kind::kAcquired,
                 controller_.status().chamfered ? kb::Source::kChamferedRules : kb::Source::kChamferlessRules);
  network_.clear();
  pretrain_from_kb();
}

StrategyStatus NncStrategy::status() const {
  const skill::ControllerStatus& s = controller_.status();
  StrategyStatus out;
  out.activity = activity_of(s.mode);
  out.zone = s.last_zone;
  out.fault = s.fault;
  out.motion_in_flight = s.motion_in_flight;
  out.in_contact = s.in_contact;
  out.learning_refused = s.learn_refused > 0 || network_.diagnostics().refused > 0;
  std::uint32_t progress = 0;
  if (s.mode == skill::Mode::kAcquisition) {
    progress = static_cast<std::uint32_t>(s.acquisition_index) * 200u / kMotionPrimitiveCount;
  } else if (s.end_z_minus_motions != 0) {
    progress = static_cast<std::uint32_t>(s.z_minus_progress) * 200u / s.end_z_minus_motions;
  }
  out.progress_half_percent = static_cast<std::uint8_t>(progress > 200 ? 200 : progress);
  out.knowledge_entries = static_cast<std::uint8_t>(kb_.size() > 255 ? 255 : kb_.size());
  out.learned_categories = network_.categories_a();
  out.motions = s.motions;
  out.alignment_motions = s.alignment_motions;
  out.patterns_learned = s.patterns_learned;
  out.z_minus_motions = s.z_minus_motions;
  return out;
}

bool NncStrategy::write_report_line(std::size_t line, TextWriter& w) const {
  const skill::ControllerStatus& s = controller_.status();
  if (line == 0) {
    w.str("skill mode=").str(skill::to_string(s.mode)).str(" zone=").token(to_string(s.last_zone))
        .str(" fault=").str(to_string(s.fault)).str(" z_minus=").u64(s.z_minus_motions)
        .str(" alignment=").u64(s.alignment_motions).str(" motions=").u64(s.motions)
        .str(" learned=").u64(s.patterns_learned).str(" learned_total=").u64(s.patterns_learned_total)
        .str(" refused=").u64(s.learn_refused).str(" insertions=").u64(s.insertions_completed)
        .str(" acquired=").u64(s.acquired_pairs).str(" chamfered=").u64(s.chamfered ? 1 : 0).ch('\n');
    return true;
  }
  if (line == 1) {
    const artmap::Diagnostics d = network_.diagnostics();
    w.str("kb entries=").u64(kb_.size()).str(" kind=").str(kb::to_string(kb_.kind())).str(" artmap categories_a=")
        .u64(d.used_a).str(" categories_b=").u64(d.used_b).str(" refused=").u64(d.refused)
        .str(" given=").u64(boot_.given_pkb ? 1 : 0).ch('\n');
    return true;
  }
  return false;
}

// ---- KnowledgeImage -----------------------------------------------------------------------------

Status NncStrategy::write_record(persist::RecordWriter& w) {
  const Result<std::size_t> n = kb_.serialise(kb_image_, sizeof kb_image_);
  if (!n.ok()) return n.status();
  std::uint8_t length[4];
  put_le32(length, static_cast<std::uint32_t>(n.value()));
  Status s = w.write(length, sizeof length);
  if (ok(s)) s = w.write(kb_image_, n.value());
  if (ok(s)) s = network_.export_weights(w);
  return s;
}

template <typename Reader>
Status NncStrategy::parse_image(Reader& r, std::uint16_t layout, std::uint32_t length) {
  boot_ = NncBoot{};  // what the next boot() does depends on this image alone
  if (layout != kPersistLayout && layout != kPersistLayoutKbOnly) return Status::kCorrupt;
  std::uint8_t prefix[4];
  Status s = r.read(prefix, sizeof prefix);
  if (!ok(s)) return s;
  const std::uint32_t n = get_le32(prefix);
  if (n > sizeof kb_image_) return Status::kCorrupt;
  s = r.read(kb_image_, n);
  if (!ok(s)) return s;
  if (kb_.parse(kb_image_, n) != kb::ImageError::kOk) return Status::kCorrupt;
  if (layout == kPersistLayoutKbOnly) {  // no weights: boot() pre-trains on the KB
    if (length != sizeof prefix + n) {
      kb_.clear();
      return Status::kCorrupt;
    }
    boot_.provisioned = true;
    return Status::kOk;
  }
  s = network_.import_weights(r);
  if (!ok(s)) {
    kb_.clear();
    network_.clear();
  }
  return s;
}

Status NncStrategy::read_record(persist::RecordReader& r, const persist::RecordInfo& info) {
  const std::uint16_t expected = info.kind == persist::kKindKnowledgeBase ? kPersistLayoutKbOnly : kPersistLayout;
  if (info.layout != expected) return Status::kCorrupt;
  return parse_image(r, info.layout, info.length);
}

Status NncStrategy::check_record(std::uint8_t kind, std::uint16_t layout, const std::uint8_t* bytes,
                                 std::size_t n) const {
  const std::uint16_t expected = kind == persist::kKindKnowledgeBase ? kPersistLayoutKbOnly : kPersistLayout;
  if ((kind != persist::kKindKnowledgeBase && kind != persist::kKindKnowledge) || layout != expected || n < 4) {
    return Status::kCorrupt;
  }
  const std::uint32_t kb_length = get_le32(bytes);
  if (kb_length > kb::kMaxImageSize || kb_length > n - 4) return Status::kCorrupt;
  if (kb::KnowledgeBase::check(bytes + 4, kb_length) != kb::ImageError::kOk) return Status::kCorrupt;
  if (layout == kPersistLayoutKbOnly) return n == 4 + kb_length ? Status::kOk : Status::kCorrupt;
  artmap::SpanSource weights(bytes + 4 + kb_length, n - 4 - kb_length);
  const Status s = network_.check_weights(weights);
  if (!ok(s)) return s;
  return weights.remaining() == 0 ? Status::kOk : Status::kCorrupt;
}

Status NncStrategy::read_legacy_image(persist::ImageReader& r, const persist::ImageInfo& info) {
  return parse_image(r, info.layout, info.length);
}

void NncStrategy::boot(bool loaded) {
  if (loaded && boot_.provisioned) {
    network_.clear();
    pretrain_from_kb();
  }
  if (!loaded && pretrain_given_pkb_ && ok(kb::load_given_pkb(kb_))) {
    network_.clear();
    pretrain_from_kb();
    boot_.given_pkb = true;
  }
}

Status write_kb_provisioning_image(Storage& storage, const kb::KnowledgeBase& base) {
  std::uint8_t image[kb::kMaxImageSize];
  const Result<std::size_t> n = base.serialise(image, sizeof image);
  if (!n.ok()) return n.status();
  persist::RecordStore store(storage);
  const Status m = store.mount();
  if (!ok(m) && m != Status::kEmpty) return m;
  return store.save(persist::kKindKnowledgeBase, kPersistLayoutKbOnly, [&](persist::RecordWriter& w) {
    std::uint8_t length[4];
    put_le32(length, static_cast<std::uint32_t>(n.value()));
    const Status s = w.write(length, sizeof length);
    return ok(s) ? w.write(image, n.value()) : s;
  });
}

}  // namespace ftskill::nnc
