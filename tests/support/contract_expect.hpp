// Lets a test expect a contract violation: call expect_contract_violation(), then the code that
// must violate its contract; the test leaves at the violation (the statements after it do not
// run), and contract_violations() counts it. Without the expectation a violation fails the test.
#pragma once

namespace ftskill::test {

void expect_contract_violation();
int contract_violations();
void reset_contract_violations();
bool expecting_contract_violation();

}  // namespace ftskill::test
