# The controller benchmark needs the whole decision path: controller, ARTMAP, fuzzy rules, CAN link.
set(BENCH_LINK fw_app fw_skill fw_fuzzy fw_proto)
