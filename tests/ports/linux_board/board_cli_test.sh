#!/bin/bash
# `ftskill board` end to end over SLCAN ptys, one scenario a run:
#   board_cli_test.sh SCENARIO FTSKILL RESPONDER BRIDGE WORKDIR
# Most scenarios run against a stand-in board (RESPONDER, board_responder: the board's transfer
# engine over a RAM store, node 3, on WORKDIR/slcan0). The scenario real_board runs the board's own
# firmware core (`ftskill run --clock realtime --can slcan:...`, node 1, with a storage file) on one
# side of BRIDGE (slcan_bridge: one bus, two SLCAN ptys) and the tool on the other. Every process a
# scenario starts is stopped at its end.
set -u
scenario=$1 ftskill=$2 responder=$3 bridge=$4 work=$5
rm -rf "$work" && mkdir -p "$work" && cd "$work" || exit 2
pids=()
trap 'for p in "${pids[@]}"; do kill "$p" 2>/dev/null; wait "$p" 2>/dev/null; done' EXIT
wait_for() { for _ in $(seq 100); do [ -e "$1" ] && return 0; sleep 0.05; done; echo "FAIL: $1 never appeared"; exit 1; }

# start_board: ftskill run as the board on the bridge's first pty (the storage file persists).
start_board() {
  "$ftskill" run --clock realtime --can "slcan:$work/board" --duration 60 --storage "$work/store.bin" \
    >>run.log 2>&1 &
  board_pid=$!
  pids+=("$board_pid")
  sleep 0.5
}
stop_board() { kill "$board_pid" 2>/dev/null; wait "$board_pid" 2>/dev/null; }

if [ "$scenario" = real_board ]; then
  "$bridge" --link "$work/board" --link "$work/robot" --duration 60 >bridge.log 2>&1 &
  pids+=($!)
  wait_for "$work/robot"
  bus=(--can "slcan:$work/robot" --node 1)
else
  "$responder" --link "$work/slcan0" --node 3 --duration 60 >responder.log 2>&1 &
  pids+=($!)
  wait_for "$work/slcan0"
  bus=(--can "slcan:$work/slcan0" --node 3)
fi

fail() { echo "FAIL: $*"; exit 1; }
# expect RC REGEX COMMAND...: the command exits RC and its output (stdout + stderr) matches REGEX.
expect() {
  local rc=$1 regex=$2
  shift 2
  local out
  out=$("$@" 2>&1)
  local got=$?
  echo "\$ ftskill ${*:2} -> $got"
  echo "$out"
  [ "$got" -eq "$rc" ] || fail "exit status $got, expected $rc: $*"
  [[ "$out" =~ $regex ]] || fail "output does not match /$regex/: $*"
}

case $scenario in
  push_pull_list)
    "$ftskill" kb export --given -o given.csv && "$ftskill" kb import given.csv -o kb.img >/dev/null || fail "kb image"
    expect 0 "0 images on node 3" "$ftskill" board list "${bus[@]}"
    # The KB image goes on the bus in the provisioning form (its length first): 4 bytes more.
    size=$(stat -c %s kb.img)
    expect 0 "pushed kb.img as kind 1 \(kb\), layout 0x0602: $((size + 4)) bytes" \
      "$ftskill" board push "${bus[@]}" --kind kb kb.img
    expect 0 "1     kb +0x0602  $((size + 4)) " "$ftskill" board list "${bus[@]}"
    expect 0 "\"name\": \"kb\"" "$ftskill" board list "${bus[@]}" --json
    expect 0 "wrote the knowledge-base image \($size bytes\) to back.img" \
      "$ftskill" board pull "${bus[@]}" --kind 1 --out back.img
    cmp kb.img back.img || fail "the pulled image differs from the pushed one"
    expect 0 "given, source hand" "$ftskill" kb show back.img
    expect 0 "wrote raw.img" "$ftskill" board pull "${bus[@]}" --kind kb --raw --out raw.img
    [ "$(stat -c %s raw.img)" -eq $((size + 4)) ] || fail "--raw is not the provisioning form"
    expect 0 "pushed raw.img as kind 1 \(kb\), layout 0x0602: $((size + 4)) bytes" \
      "$ftskill" board push "${bus[@]}" --kind kb raw.img
    ;;
  config)
    expect 1 "the board holds no configuration record" "$ftskill" board config get "${bus[@]}"
    expect 0 "pushed the configuration as kind 3 \(config\)" \
      "$ftskill" board config set "${bus[@]}" limits.force_n=35 steps.insertion_um=150
    expect 0 "limits.force_n=35 .*steps.insertion_um=150 " \
      "$ftskill" board config get "${bus[@]}" limits.force_n steps.insertion_um
    expect 0 "\"limits.force_n\": 35" "$ftskill" board config get "${bus[@]}" limits.force_n --json
    "$ftskill" board pull "${bus[@]}" --kind config --out before.img >/dev/null || fail "pull"
    # A value out of range, a record the cross-field rules refuse: named, and nothing pushed.
    expect 3 "limits.force_n=99999 refused: limits.force_n must be 0.1 .. 5000 N" \
      "$ftskill" board config set "${bus[@]}" limits.force_n=99999
    expect 3 "nothing pushed: calibration.matrix.fx.7 must be 0 past calibration.channels" \
      "$ftskill" board config set "${bus[@]}" calibration.channels=6 calibration.matrix.fx.7=1
    printf 'limits.force_n = 30   # lower\n\n# a comment\nlimits.torque_nm=abc\n' >bad.cfg
    expect 3 "bad.cfg:4: limits.torque_nm=abc refused: limits.torque_nm must be" \
      "$ftskill" board config load "${bus[@]}" bad.cfg
    printf 'limits.force_n=30\nlimits.forse_n=1\n' >typo.cfg
    expect 3 "typo.cfg:2: no field named limits.forse_n" "$ftskill" board config load "${bus[@]}" typo.cfg
    "$ftskill" board pull "${bus[@]}" --kind config --out after.img >/dev/null || fail "pull"
    cmp before.img after.img || fail "a refused change reached the board"
    # What get prints loads back unchanged; a file's value is pushed.
    "$ftskill" board config get "${bus[@]}" >cell.cfg || fail "get"
    expect 0 "no change" "$ftskill" board config load "${bus[@]}" cell.cfg
    printf 'limits.force_n = 30   # lower\n' >good.cfg
    expect 0 "pushed the configuration" "$ftskill" board config load "${bus[@]}" good.cfg
    expect 0 "limits.force_n=30 " "$ftskill" board config get "${bus[@]}" limits.force_n
    ;;
  refusals)
    "$ftskill" kb export --given -o given.csv && "$ftskill" kb import given.csv -o kb.img >/dev/null || fail "kb image"
    expect 1 "refused: layout version — the board does not read layout version 0x0009 of kind 1 \(kb\); it takes layout version 0x0602" \
      "$ftskill" board push "${bus[@]}" --kind kb --layout 9 kb.img
    expect 1 "refused: unknown kind — the board takes no image of kind 5 \(skill\); it takes kind 1 \(kb\), kind 3 \(config\), kind 8 \(key\)" \
      "$ftskill" board push "${bus[@]}" --kind skill --layout 1 kb.img
    expect 1 "refused: unknown kind — the board reads back no image of kind 8 \(key\)" \
      "$ftskill" board pull "${bus[@]}" --kind key --out key.img
    expect 1 "refused: size — the board holds no image of kind 3 \(config\)" \
      "$ftskill" board pull "${bus[@]}" --kind config --out config.img
    head -c 100 /dev/urandom >big.key && cat big.key big.key >bigger.key
    expect 1 "refused: size — the board takes at most 64 bytes of kind 8 \(key\)" \
      "$ftskill" board push "${bus[@]}" --kind 8 --layout 1 bigger.key
    ;;
  real_board)
    "$ftskill" kb export --given -o given.csv && "$ftskill" kb import given.csv -o kb.img >/dev/null || fail "kb image"
    start_board
    expect 0 "configuration: the development defaults, format 0x0001.*0 images on node 1" "$ftskill" board info "${bus[@]}"
    expect 0 "pushed kb.img as kind 1 \(kb\), layout 0x0602" "$ftskill" board push "${bus[@]}" --kind kb kb.img
    expect 0 "pushed the configuration" "$ftskill" board config set "${bus[@]}" limits.force_n=35
    expect 0 "configuration: the development defaults \(a newer record takes effect at the next reset\).*store: 2 images" \
      "$ftskill" board info "${bus[@]}"
    expect 0 "\"pending\": true" "$ftskill" board info "${bus[@]}" --json
    # After a reset the board runs the stored record, and still holds the knowledge base.
    stop_board
    start_board
    expect 0 "configuration: configured, format 0x0001" "$ftskill" board info "${bus[@]}"
    expect 0 "limits.force_n=35 " "$ftskill" board config get "${bus[@]}" limits.force_n
    expect 0 "wrote the knowledge-base image" "$ftskill" board pull "${bus[@]}" --kind kb --out back.img
    cmp kb.img back.img || fail "the knowledge base pulled after the reset differs from the one pushed"
    expect 1 "refused: unknown kind — the board takes no image of kind 5 \(skill\)" \
      "$ftskill" board push "${bus[@]}" --kind skill --layout 1 kb.img
    ;;
  timeout)
    expect 4 "timeout: the board did not answer list completely \(3 tries, 50 ms each\); is a board at node 4" \
      "$ftskill" board list --can "slcan:$work/slcan0" --node 4 --timeout-ms 50 --retries 2
    ;;
  *) fail "unknown scenario $scenario" ;;
esac
echo "PASS $scenario"
