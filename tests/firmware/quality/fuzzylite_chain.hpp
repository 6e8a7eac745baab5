// tests/firmware/quality/fuzzylite_chain.hpp — seed 004's two-layer evaluator built in fuzzylite 6
// from a quality::RuleTable: the evaluator's independent oracle and the host benchmark's
// competitor (docs/compliance.md, "Verification").
//
// Three engines chained through their crisp outputs, as Fig. 4: "forces" (fy, fz -> a) and
// "progress" (z, dz -> b), whose outputs are set as the inputs of "score" (a, b -> quality).
// Each: two InputVariables locked to the range of their terms' peaks (fuzzylite clamps the value,
// the evaluator's "beyond the outermost peak counts as that peak"), five Triangle terms each;
// Minimum conjunction (Eq. 16); an OutputVariable with five Constant terms (the singletons), no
// aggregation and WeightedAverage (the discrete centroid of Eq. 17 over every fired rule), its
// default value the table's no-rule output. The rules are parsed from text ("if fy is VG and fz
// is G then a is G"), so the grid-to-rule numbering is checked too. The oracle reads every rule's
// activation degree. Include this before CppUTest's headers; build it before CppUTest's leak
// checks start.
#pragma once

#include <array>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>

#include <fl/Headers.h>

#include "quality/quality.hpp"

namespace ftskill::quality::oracle {

class FuzzyliteChain {
 public:
  explicit FuzzyliteChain(const RuleTable& t) {
    static const char* inputs[kSystemCount][2] = {{"fy", "fz"}, {"z", "dz"}, {"a", "b"}};
    static const char* outputs[kSystemCount] = {"a", "b", "quality"};
    static const char* names[kSystemCount] = {"forces", "progress", "score"};
    for (int k = 0; k < kSystemCount; ++k) {
      const FuzzySystem& s = t.system[k];
      auto& e = engine_[static_cast<std::size_t>(k)];
      e.reset(new fl::Engine(names[k]));
      for (int i = 0; i < 2; ++i) {
        const InputTerms& terms = s.input[i];
        const double lo = std::fmin(terms.term[0].b, terms.term[kGradeCount - 1].b);
        const double hi = std::fmax(terms.term[0].b, terms.term[kGradeCount - 1].b);
        auto* v = new fl::InputVariable(inputs[k][i], lo, hi);
        v->setLockValueInRange(true);
        for (int g = 0; g < kGradeCount; ++g) {
          const Triangle& tr = terms.term[g];
          v->addTerm(new fl::Triangle(to_string(static_cast<Grade>(g)), tr.a, tr.b, tr.c));
        }
        e->addInputVariable(v);
        in_[static_cast<std::size_t>(k)][static_cast<std::size_t>(i)] = v;
      }
      auto* out = new fl::OutputVariable(outputs[k], -1.0, 0.0);
      out->setDefuzzifier(new fl::WeightedAverage("Automatic"));
      out->setAggregation(nullptr);
      out->setDefaultValue(s.no_rule_output);
      out->setLockValueInRange(false);
      for (int g = 0; g < kGradeCount; ++g) out->addTerm(new fl::Constant(to_string(static_cast<Grade>(g)), s.output[g]));
      e->addOutputVariable(out);
      out_[static_cast<std::size_t>(k)] = out;
      auto* rules = new fl::RuleBlock("table1");
      rules->setConjunction(new fl::Minimum);
      rules->setDisjunction(nullptr);
      rules->setImplication(nullptr);
      rules->setActivation(new fl::General);
      for (int j = 0; j < kGradeCount; ++j) {
        for (int i = 0; i < kGradeCount; ++i) {
          const int n = rule_index(i, j);
          const std::string text = std::string("if ") + inputs[k][0] + " is " + to_string(static_cast<Grade>(i)) + " and " +
                                   inputs[k][1] + " is " + to_string(static_cast<Grade>(j)) + " then " + outputs[k] +
                                   " is " + to_string(s.consequent[n]);
          fl::Rule* r = fl::Rule::parse(text, e.get());
          rules->addRule(r);
          rule_[static_cast<std::size_t>(k)][static_cast<std::size_t>(n)] = r;
        }
      }
      e->addRuleBlock(rules);
      std::string status;
      if (!e->isReady(&status)) throw std::runtime_error(std::string("fuzzylite engine ") + names[k] + " not ready: " + status);
    }
  }

  struct Result {
    double a, b, quality;
  };

  // One evaluation: |fy|, |fz| (Eqs. 11, 12) into "forces", z and dz into "progress", their
  // crisp outputs into "score".
  Result evaluate(double fy, double fz, double z, double dz) {
    const double a = run(kForces, std::fabs(fy), std::fabs(fz));
    const double b = run(kProgress, z, dz);
    return Result{a, b, run(kScore, a, b)};
  }

  // The activation degree of rule R(n + 1) of system k in the last evaluation.
  double activation(int k, int n) const {
    return rule_[static_cast<std::size_t>(k)][static_cast<std::size_t>(n)]->getActivationDegree();
  }

 private:
  double run(int k, double x1, double x2) {
    const auto s = static_cast<std::size_t>(k);
    in_[s][0]->setValue(x1);
    in_[s][1]->setValue(x2);
    engine_[s]->process();
    return out_[s]->getValue();
  }

  std::array<std::unique_ptr<fl::Engine>, kSystemCount> engine_;
  std::array<std::array<fl::InputVariable*, 2>, kSystemCount> in_{};
  std::array<fl::OutputVariable*, kSystemCount> out_{};
  std::array<std::array<fl::Rule*, kRulesPerSystem>, kSystemCount> rule_{};
};

}  // namespace ftskill::quality::oracle
