// firmware/nnc/nnc_strategy.hpp — seed 000 as a strategy of the board: the neural network
// controller (firmware/skill) on a Fuzzy ARTMAP (firmware/artmap), the fuzzy rules
// (firmware/fuzzy) and the knowledge base (firmware/kb), with its ACQ-PKB acquisition, behind the
// core's Strategy seam, and its knowledge (KB + ARTMAP weights) behind persist's KnowledgeImage.
//
// Commands (core/strategy.hpp CommandKind): kStart -> an insertion (option 0 detect / 1 chamfered
// / 2 chamferless rules; argument: depth in um -> the end condition, 0: the settings'); kAcquire ->
// clear the KB, run the ACQ-PKB acquisition, then re-train the ARTMAP on the acquired base (the
// configured epochs) and ask for a save; kStop -> stop; kForget -> empty KB and ARTMAP, ask for a
// save (idle only); kResume -> leave error recovery (resume the insertion) or clear a latched fault.
// A kStart or kAcquire while moving, or kForget while moving, is kRefused.
//
// Knowledge image: a record of kind persist::kKindKnowledge, layout kPersistLayout (u32 KB image
// length, the KB image in firmware/kb's format, then the ARTMAP weights,
// FuzzyArtmap::export_weights), or a provisioning record of kind persist::kKindKnowledgeBase,
// layout kPersistLayoutKbOnly (the KB alone: boot() pre-trains the ARTMAP on it). The first
// firmware's two-slot images (the same two layouts) still load (read_legacy_image). Without a loaded
// image, boot() loads the GVN-PKB and pre-trains on it (seed 000: 2 epochs) when pretrain_given_pkb.
//
// Requests: each controller action becomes one request (kMotion with its phase, kStop, kFault,
// kSave for a learned pair, kFinished followed by a kSave for a completed insertion or, after the
// re-training, a completed acquisition: phase kExploration).
//
// Cost: on_percept() is the controller's (one ARTMAP prediction and at most one learning step,
// docs/performance.md); boot() and the end of an acquisition pre-train (epochs x KB pairs ARTMAP
// learning steps, bounded by kb::kMaxEntries). No allocation. Memory: the ARTMAP (kArtaCapacity
// categories), the KB and a staging buffer of kb::kMaxImageSize bytes for saves and loads.
#pragma once

#include <cstddef>
#include <cstdint>

#include "artmap/artmap.hpp"
#include "core/strategy.hpp"
#include "fuzzy/fuzzy.hpp"
#include "kb/kb.hpp"
#include "persist/knowledge_image.hpp"
#include "platform/storage.hpp"
#include "skill/controller.hpp"

namespace ftskill::nnc {

constexpr int kArtaCapacity = 256;  // the memory budgets hold with 256 ARTa categories (docs/performance.md, "Memory budgets of the board image")
constexpr int kArtbCapacity = 16;   // 12 primitives fit with room
// Layout id of the persisted payload: u32 KB image length, the KB image (firmware/kb format), then
// the ARTMAP weights (FuzzyArtmap::export_weights). A new payload layout gets a new id.
constexpr std::uint16_t kPersistLayout = 0x0601;
// Layout id of a provisioning image: u32 KB image length and the KB image, no weights. This is how a
// board gets a knowledge base it did not acquire (the ACQ-PKB of another part, a hand-made base): a
// production or host tool writes it into the erased partition, as one flashes any image, with
// write_kb_provisioning_image(). At boot the board loads the KB from it and pre-trains the ARTMAP on
// it (the configured epochs, as after an acquisition; NncBoot::provisioned); its first save
// replaces it with a kPersistLayout image in the other slot.
constexpr std::uint16_t kPersistLayoutKbOnly = 0x0602;
using ControllerNetwork = artmap::FuzzyArtmap<6, kArtaCapacity, kArtbCapacity, 6>;
// The largest payload of a knowledge record (kPersistLayout): the u32 length prefix, the largest KB
// image and the largest ARTMAP export (what an image transfer must be able to stage).
constexpr std::size_t kMaxKnowledgeRecordSize =
    4 + kb::kMaxImageSize + 10 + kArtaCapacity * (4 * 6 + 2) + kArtbCapacity * 4 * 6;

struct NncConfig {
  skill::ControllerSettings controller{};
  skill::KnowledgeAcquisitionSettings knowledge_acquisition{};
  artmap::Config artmap{};
  fuzzy::Thresholds fuzzy = fuzzy::kDefaultThresholds;  // invalid thresholds keep the defaults
  fuzzy::ChamferDecisionConfig chamfer = fuzzy::kDefaultChamferDecision;
  bool pretrain_given_pkb = true;  // no persisted image at boot: GVN-PKB + pre-training
};

// What boot() did.
struct NncBoot {
  bool given_pkb = false;          // GVN-PKB loaded and pre-trained
  std::uint32_t pretrained_pairs = 0;
  bool provisioned = false;        // the image was a kPersistLayoutKbOnly KB: pre-trained on it
};

// Writes `base` as a provisioning record (kind persist::kKindKnowledgeBase, layout
// kPersistLayoutKbOnly) into `storage`'s RecordStore: what flashing a KB does. For a production or
// host tool before the board boots; not while an Application uses the same storage. kOk, or the
// store's error (kFull when the partition is too small; nothing changes then). Cost: at most one
// slot erase and O(image) programming; kb::kMaxImageSize bytes of stack for the serialised KB.
[[nodiscard]] Status write_kb_provisioning_image(Storage& storage, const kb::KnowledgeBase& base);

class NncStrategy final : public Strategy, public persist::KnowledgeImage {
 public:
  explicit NncStrategy(const NncConfig& config);
  NncStrategy(const NncStrategy&) = delete;
  NncStrategy& operator=(const NncStrategy&) = delete;

  // Strategy (core/strategy.hpp).
  [[nodiscard]] Status on_command(const Command& c, std::uint64_t now_us) override;
  void on_motion_done(std::uint64_t now_us) override { controller_.on_motion_ack(true, now_us); }
  void on_robot_state(RobotState, std::uint64_t) override {}  // seed 000 decides from the wrench alone
  void on_fault(Fault cause, std::uint64_t now_us) override { controller_.on_fault(cause, now_us); }
  void on_percept(const Percept& p) override { controller_.on_percept(p); }
  void on_tick(std::uint64_t now_us) override { controller_.on_tick(now_us); }
  bool take_request(Request& out) override;
  StrategyStatus status() const override;
  // Line 0: skill mode=M zone=Z fault=F z_minus=N alignment=N motions=N learned=N learned_total=N
  //         refused=N insertions=N acquired=N chamfered=0|1
  // Line 1: kb entries=N kind=K artmap categories_a=N categories_b=N refused=N given=0|1
  bool write_report_line(std::size_t line, TextWriter& w) const override;

  // KnowledgeImage (persist/knowledge_image.hpp).
  std::uint8_t kind() const override { return persist::kKindKnowledge; }
  std::uint8_t provisioning_kind() const override { return persist::kKindKnowledgeBase; }
  std::uint16_t layout() const override { return kPersistLayout; }
  [[nodiscard]] Status write_record(persist::RecordWriter& w) override;
  [[nodiscard]] Status read_record(persist::RecordReader& r, const persist::RecordInfo& info) override;
  [[nodiscard]] Status read_legacy_image(persist::ImageReader& r, const persist::ImageInfo& info) override;
  // kOk when read_record() takes the payload: the kind's layout, the KB image's own checks
  // (kb::KnowledgeBase::check), for kKindKnowledge the ARTMAP export's (check_weights), and the
  // exact length. O(n), no state change.
  [[nodiscard]] Status check_record(std::uint8_t kind, std::uint16_t layout, const std::uint8_t* bytes,
                                    std::size_t n) const override;
  // After a load: the provisioned KB pre-trains the ARTMAP; nothing loaded: the GVN-PKB (when
  // configured). Called once at boot, and again after an image transfer replaced the knowledge.
  void boot(bool loaded) override;

  const skill::NeuralNetworkController& controller() const { return controller_; }
  const kb::KnowledgeBase& knowledge_base() const { return kb_; }
  const ControllerNetwork& network() const { return network_; }
  const NncBoot& boot_report() const { return boot_; }

 private:
  // The controller's seams (skill/seams.hpp) onto the modules.
  class ArtmapNetwork final : public skill::Network {
   public:
    explicit ArtmapNetwork(ControllerNetwork& network) : network_(network) {}
    MotionPrimitive predict(const NormalisedWrench& p) override;
    [[nodiscard]] Status learn(const NormalisedWrench& p, MotionPrimitive m) override;

   private:
    ControllerNetwork& network_;
  };
  class FuzzyRuleBook final : public skill::RuleBook {
   public:
    FuzzyRuleBook(const fuzzy::Classifier& classifier, const fuzzy::ChamferDecisionConfig& chamfer)
        : classifier_(classifier), chamfer_(chamfer) {}
    MotionPrimitive classify(const NormalisedWrench& p, bool chamfered) override;
    bool chamfered(const NormalisedWrench& p) override;

   private:
    const fuzzy::Classifier& classifier_;
    const fuzzy::ChamferDecisionConfig& chamfer_;
  };
  class KnowledgeBaseSeam final : public skill::KnowledgeSink, public skill::KnowledgeSource {
   public:
    explicit KnowledgeBaseSeam(kb::KnowledgeBase& base) : kb_(base) {}
    [[nodiscard]] Status store(const NormalisedWrench& p, MotionPrimitive m, skill::KnowledgeOrigin origin) override;
    bool pair(std::size_t i, NormalisedWrench& p, MotionPrimitive& m) override;

   private:
    kb::KnowledgeBase& kb_;
  };

  bool idle() const;
  // Reads a payload of `layout` and `length` bytes (either store's reader). kCorrupt for another
  // layout or a payload that does not parse; the knowledge is empty then.
  template <typename Reader>
  Status parse_image(Reader& r, std::uint16_t layout, std::uint32_t length);
  void after_acquisition();
  void pretrain_from_kb();

  // What the strategy itself needs of NncConfig (the controller, the ARTMAP and the classifier keep
  // their own settings).
  skill::KnowledgeAcquisitionSettings knowledge_acquisition_;
  fuzzy::ChamferDecisionConfig chamfer_;
  std::uint8_t pretrain_epochs_;
  bool pretrain_given_pkb_;
  fuzzy::Classifier classifier_;
  kb::KnowledgeBase kb_;
  ControllerNetwork network_;
  ArtmapNetwork network_seam_{network_};
  FuzzyRuleBook rules_seam_{classifier_, chamfer_};
  KnowledgeBaseSeam kb_seam_{kb_};
  skill::NeuralNetworkController controller_;
  NncBoot boot_;
  bool save_pending_ = false;  // a kSave to hand out before the controller's next action
  std::uint8_t kb_image_[kb::kMaxImageSize] = {};  // staging for the KB part of a save or load
};

}  // namespace ftskill::nnc
