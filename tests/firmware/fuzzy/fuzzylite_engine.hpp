// tests/firmware/fuzzy/fuzzylite_engine.hpp — seed 000's fuzzy classifier built in fuzzylite 6,
// the classifier's independent oracle (docs/fuzzy.md, "5. Verification") and the host benchmark's competitor.
//
// Same shapes as the seed's code: neg = Trapezoid(-1, -1, m_neg, 0.5) (a shoulder), med =
// Triangle(m_neg, 0.5, m_med), pos = Trapezoid(0.5, m_med, 2, 2); conjunction AlgebraicProduct.
// The output "dir" has one Constant term per primitive and a WeightedAverage defuzzifier (a TSK
// output, the cheapest fuzzylite offers); the oracle reads each rule's activation degree.
// Include this before CppUTest's headers; build it before CppUTest's leak checks start.
#pragma once

#include <array>
#include <memory>
#include <stdexcept>
#include <string>

#include <fl/Headers.h>

#include "core/motion.hpp"

namespace ftskill::fuzzy::oracle {

class FuzzyliteClassifier {
 public:
  explicit FuzzyliteClassifier(bool chamferless) : engine_(new fl::Engine("ftskill")) {
    static const char* names[6] = {"fx", "fy", "fz", "mx", "my", "mz"};
    for (int i = 0; i < 6; ++i) {
      auto* v = new fl::InputVariable(names[i], 0.0, 1.0);
      v->setLockValueInRange(false);
      neg_[i] = new fl::Trapezoid("neg", -1.0, -1.0, 0.4, 0.5);
      med_[i] = new fl::Triangle("med", 0.4, 0.5, 0.6);
      pos_[i] = new fl::Trapezoid("pos", 0.5, 0.6, 2.0, 2.0);
      v->addTerm(neg_[i]);
      v->addTerm(med_[i]);
      v->addTerm(pos_[i]);
      engine_->addInputVariable(v);
      inputs_[i] = v;
    }
    auto* dir = new fl::OutputVariable("dir", 0.0, 11.0);
    dir->setDefuzzifier(new fl::WeightedAverage("Automatic"));
    dir->setAggregation(nullptr);
    dir->setDefaultValue(fl::nan);
    for (int m = 0; m < 12; ++m) dir->addTerm(new fl::Constant(term_name(m), m));
    engine_->addOutputVariable(dir);
    auto* rules = new fl::RuleBlock("seed000");
    rules->setConjunction(new fl::AlgebraicProduct);
    rules->setDisjunction(nullptr);
    rules->setImplication(nullptr);
    rules->setActivation(new fl::General);
    // Seed 000 §4.2.2, the rules as printed ("If (F_x is pos) and (F_y is med) ... then (Dir is X+)").
    static const char* chamfered[12] = {
        "fx is pos and fy is med and fz is pos and mx is med and my is pos and mz is med",
        "fx is neg and fy is med and fz is pos and mx is med and my is neg and mz is med",
        "fx is med and fy is pos and fz is pos and mx is neg and my is med and mz is med",
        "fx is med and fy is neg and fz is pos and mx is pos and my is med and mz is med",
        "fx is med and fy is med and fz is pos and mx is med and my is med and mz is med",
        "fx is med and fy is med and fz is med and mx is med and my is med and mz is med",
        "fx is med and fy is med and fz is pos and mx is med and my is med and mz is pos",
        "fx is med and fy is med and fz is pos and mx is med and my is med and mz is neg",
        "fx is pos and fy is pos and fz is pos and mx is neg and my is pos and mz is med",
        "fx is pos and fy is neg and fz is pos and mx is pos and my is pos and mz is med",
        "fx is neg and fy is pos and fz is pos and mx is neg and my is neg and mz is med",
        "fx is neg and fy is neg and fz is pos and mx is pos and my is neg and mz is med",
    };
    for (int m = 0; m < 12; ++m) {
      std::string antecedent = chamfered[m];
      if (chamferless) antecedent = antecedent.substr(antecedent.find("fz is"));  // drop Fx, Fy
      rule_[m] = fl::Rule::parse("if " + antecedent + " then dir is " + term_name(m), engine_.get());
      rules->addRule(rule_[m]);
    }
    engine_->addRuleBlock(rules);
    std::string status;
    if (!engine_->isReady(&status)) throw std::runtime_error("fuzzylite engine not ready: " + status);
  }

  // Sets m_fneg, m_fmed, m_mneg, m_mmed.
  void set_limits(double fneg, double fmed, double mneg, double mmed) {
    for (int i = 0; i < 6; ++i) {
      const double lo = i < 3 ? fneg : mneg, hi = i < 3 ? fmed : mmed;
      neg_[i]->setVertexC(lo);
      med_[i]->setVertexA(lo);
      med_[i]->setVertexC(hi);
      pos_[i]->setVertexB(hi);
    }
  }

  // Runs the inference; activations out[0..12) in the seed's order.
  void activations(const double x[6], std::array<double, 12>& out) {
    for (int i = 0; i < 6; ++i) inputs_[i]->setValue(x[i]);
    engine_->process();
    for (int m = 0; m < 12; ++m) out[static_cast<std::size_t>(m)] = rule_[m]->getActivationDegree();
  }

  // Maximum activation (first on a tie); -1 when none reaches 1e-6 (fuzzylite's zero).
  int classify(const double x[6], double* activation = nullptr) {
    std::array<double, 12> a{};
    activations(x, a);
    int best = -1;
    double bv = 1e-6;
    for (int m = 0; m < 12; ++m) {
      if (a[static_cast<std::size_t>(m)] >= bv && (best < 0 || a[static_cast<std::size_t>(m)] > bv)) {
        best = m;
        bv = a[static_cast<std::size_t>(m)];
      }
    }
    if (activation) *activation = best < 0 ? 0.0 : bv;
    return best;
  }

 private:
  static std::string term_name(int m) {
    static const char* n[12] = {"xplus", "xminus", "yplus", "yminus", "zplus", "zminus",
                                "rzplus", "rzminus", "xplusyplus", "xplusyminus", "xminusyplus", "xminusyminus"};
    return n[m];
  }

  std::unique_ptr<fl::Engine> engine_;
  fl::InputVariable* inputs_[6]{};
  fl::Trapezoid* neg_[6]{};
  fl::Triangle* med_[6]{};
  fl::Trapezoid* pos_[6]{};
  fl::Rule* rule_[12]{};
};

}  // namespace ftskill::fuzzy::oracle
