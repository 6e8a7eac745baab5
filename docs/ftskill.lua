-- docs/ftskill.lua — Wireshark/tshark dissector for the ftskill CAN protocol (docs/can-protocol.md).
--
--   tshark -X lua_script:docs/ftskill.lua -r capture.pcap                     (LINKTYPE 227)
--   tshark -X lua_script:docs/ftskill.lua -r capture.log                      (candump log)
--   tshark -X lua_script:docs/ftskill.lua -r capture.pcap -T fields -e ftskill.message -e ftskill.e2e
--   Wireshark: copy to ~/.local/lib/wireshark/plugins/ (or Help > About > Folders > Personal Lua Plugins).
--
-- Every ftskill frame of nodes 1..15 is named (ftskill.message), its node (ftskill.node) and every
-- signal decoded as a field ftskill.<message>.<signal> (lower case), with value tables and the
-- physical value for scaled signals. For FT_MOTION, FT_STOP, ROBOT_COMMAND and ROBOT_POSE_* the E2E CRC is
-- checked (ftskill.e2e = "ok" or "bad crc"): CRC-8 poly 0x1D, init 0, over Data ID (= CAN id)
-- low, high, bytes 1..7. Registered on the "can.id" dissector table for each identifier.
-- FT_IDENTITY is multiplexed by its Row, FT_TRANSFER and ROBOT_TRANSFER by their Command (byte 0, the DBC's `M`): only
-- the signals of that command (`mN`, here mux = N) are decoded; Command 128..255 is a data segment,
-- shown as ftskill.<message>.sequence (Command - 128) and ftskill.<message>.data (bytes 1-7).
-- The message table below mirrors docs/ftskill.dbc (tests/interop/can checks the output).

local ftskill = Proto("ftskill", "ftskill F/T board CAN protocol")

local messages = {
  {name = "FT_FAULT", base = 0x080, dlc = 8, sender = "FTSKILL", signals = {
    {name = "EmcyCode", start = 0, length = 16, signed = false, factor = 1.0, unit = ""},
    {name = "ErrorRegister", start = 16, length = 8, signed = false, factor = 1.0, unit = ""},
    {name = "FaultCode", start = 24, length = 8, signed = false, factor = 1.0, unit = "", values = {[0] = "none", [1] = "heartbeat lost", [2] = "ack timeout", [3] = "motion failed", [4] = "bus off", [5] = "force overload", [6] = "torque overload", [7] = "sensor fault", [8] = "artmap full", [9] = "knowledge base corrupt", [10] = "contract violation", [11] = "tx overflow", [12] = "unknown contact state", [13] = "merit limit", [14] = "motion refused", [15] = "no contact", [16] = "acquisition timeout", [17] = "motion budget", [18] = "monitor unknown state", [19] = "monitor timing alarm"}},
    {name = "FaultData", start = 32, length = 32, signed = false, factor = 1.0, unit = ""},
  }},
  {name = "FT_STOP", base = 0x090, dlc = 8, sender = "FTSKILL", signals = {
    {name = "Crc", start = 0, length = 8, signed = false, factor = 1.0, unit = ""},
    {name = "Counter", start = 8, length = 4, signed = false, factor = 1.0, unit = ""},
    {name = "Reason", start = 16, length = 8, signed = false, factor = 1.0, unit = "", values = {[0] = "robot command", [1] = "insertion complete", [2] = "fault", [3] = "heartbeat lost", [4] = "ack timeout", [5] = "overload", [6] = "sensor fault", [7] = "unknown contact state", [8] = "acquisition complete", [9] = "monitor"}},
    {name = "FaultCode", start = 24, length = 8, signed = false, factor = 1.0, unit = "", values = {[0] = "none", [1] = "heartbeat lost", [2] = "ack timeout", [3] = "motion failed", [4] = "bus off", [5] = "force overload", [6] = "torque overload", [7] = "sensor fault", [8] = "artmap full", [9] = "knowledge base corrupt", [10] = "contract violation", [11] = "tx overflow", [12] = "unknown contact state", [13] = "merit limit", [14] = "motion refused", [15] = "no contact", [16] = "acquisition timeout", [17] = "motion budget", [18] = "monitor unknown state", [19] = "monitor timing alarm"}},
    {name = "LastSequence", start = 32, length = 16, signed = false, factor = 1.0, unit = ""},
  }},
  {name = "ROBOT_COMMAND", base = 0x0A0, dlc = 8, sender = "ROBOT", signals = {
    {name = "Crc", start = 0, length = 8, signed = false, factor = 1.0, unit = ""},
    {name = "Counter", start = 8, length = 4, signed = false, factor = 1.0, unit = ""},
    {name = "Command", start = 16, length = 8, signed = false, factor = 1.0, unit = "", values = {[1] = "acquire knowledge base", [2] = "insert", [3] = "monitor", [4] = "stop", [5] = "tare", [6] = "clear knowledge base", [7] = "reposition done", [8] = "select strategy", [9] = "monitors", [10] = "identify"}},
    {name = "Option", start = 24, length = 8, signed = false, factor = 1.0, unit = ""},
    {name = "Argument", start = 32, length = 32, signed = false, factor = 1.0, unit = "um"},
  }},
  {name = "FT_MOTION", base = 0x100, dlc = 8, sender = "FTSKILL", signals = {
    {name = "Crc", start = 0, length = 8, signed = false, factor = 1.0, unit = ""},
    {name = "Counter", start = 8, length = 4, signed = false, factor = 1.0, unit = ""},
    {name = "Primitive", start = 16, length = 8, signed = false, factor = 1.0, unit = "", values = {[0] = "X+", [1] = "X-", [2] = "Y+", [3] = "Y-", [4] = "Z+", [5] = "Z-", [6] = "Rz+", [7] = "Rz-", [8] = "X+Y+", [9] = "X+Y-", [10] = "X-Y+", [11] = "X-Y-"}},
    {name = "Phase", start = 24, length = 8, signed = false, factor = 1.0, unit = "", values = {[0] = "alignment", [1] = "insertion", [2] = "exploration", [3] = "recovery"}},
    {name = "Step", start = 32, length = 16, signed = false, factor = 1.0, unit = "um|mdeg"},
    {name = "Sequence", start = 48, length = 16, signed = false, factor = 1.0, unit = ""},
  }},
  {name = "ROBOT_MOTION_ACK", base = 0x110, dlc = 4, sender = "ROBOT", signals = {
    {name = "Sequence", start = 0, length = 16, signed = false, factor = 1.0, unit = ""},
    {name = "Result", start = 16, length = 8, signed = false, factor = 1.0, unit = "", values = {[0] = "done", [1] = "failed"}},
  }},
  {name = "ROBOT_POSE_XY", base = 0x150, dlc = 8, sender = "ROBOT", signals = {
    {name = "Crc", start = 0, length = 8, signed = false, factor = 1.0, unit = ""},
    {name = "Counter", start = 8, length = 4, signed = false, factor = 1.0, unit = ""},
    {name = "Sample", start = 12, length = 4, signed = false, factor = 1.0, unit = ""},
    {name = "X", start = 16, length = 24, signed = true, factor = 1.0, unit = "um"},
    {name = "Y", start = 40, length = 24, signed = true, factor = 1.0, unit = "um"},
  }},
  {name = "ROBOT_POSE_Z", base = 0x160, dlc = 8, sender = "ROBOT", signals = {
    {name = "Crc", start = 0, length = 8, signed = false, factor = 1.0, unit = ""},
    {name = "Counter", start = 8, length = 4, signed = false, factor = 1.0, unit = ""},
    {name = "Sample", start = 12, length = 4, signed = false, factor = 1.0, unit = ""},
    {name = "Z", start = 16, length = 24, signed = true, factor = 1.0, unit = "um"},
  }},
  {name = "ROBOT_POSE_ROTATION", base = 0x170, dlc = 8, sender = "ROBOT", signals = {
    {name = "Crc", start = 0, length = 8, signed = false, factor = 1.0, unit = ""},
    {name = "Counter", start = 8, length = 4, signed = false, factor = 1.0, unit = ""},
    {name = "Sample", start = 12, length = 4, signed = false, factor = 1.0, unit = ""},
    {name = "Roll", start = 16, length = 16, signed = true, factor = 0.01, unit = "deg"},
    {name = "Pitch", start = 32, length = 16, signed = true, factor = 0.01, unit = "deg"},
    {name = "Yaw", start = 48, length = 16, signed = true, factor = 0.01, unit = "deg"},
  }},
  {name = "ROBOT_TOOL_ORIENTATION", base = 0x180, dlc = 8, sender = "ROBOT", signals = {
    {name = "Gx", start = 0, length = 16, signed = true, factor = 6.103515625e-05, unit = ""},
    {name = "Gy", start = 16, length = 16, signed = true, factor = 6.103515625e-05, unit = ""},
    {name = "Gz", start = 32, length = 16, signed = true, factor = 6.103515625e-05, unit = ""},
  }},
  {name = "FT_STATUS", base = 0x190, dlc = 8, sender = "FTSKILL", signals = {
    {name = "Mode", start = 0, length = 8, signed = false, factor = 1.0, unit = "", values = {[0] = "idle", [1] = "acquiring knowledge base", [2] = "inserting", [3] = "monitoring", [4] = "stopped", [5] = "fault", [6] = "taring"}},
    {name = "Zone", start = 8, length = 8, signed = false, factor = 1.0, unit = "", values = {[0] = "none", [1] = "learning", [2] = "recall", [3] = "error recovery"}},
    {name = "Progress", start = 16, length = 8, signed = false, factor = 0.5, unit = "%"},
    {name = "PkbCount", start = 24, length = 8, signed = false, factor = 1.0, unit = ""},
    {name = "EkbCount", start = 32, length = 16, signed = false, factor = 1.0, unit = ""},
    {name = "FaultBits", start = 48, length = 16, signed = false, factor = 1.0, unit = ""},
  }},
  {name = "ROBOT_HEARTBEAT", base = 0x1A0, dlc = 2, sender = "ROBOT", signals = {
    {name = "RobotState", start = 0, length = 8, signed = false, factor = 1.0, unit = "", values = {[0] = "idle", [1] = "ready", [2] = "moving", [3] = "fault"}},
    {name = "Alive", start = 8, length = 8, signed = false, factor = 1.0, unit = ""},
  }},
  {name = "FT_PROGRESS", base = 0x1B0, dlc = 8, sender = "FTSKILL", signals = {
    {name = "Motions", start = 0, length = 16, signed = false, factor = 1.0, unit = ""},
    {name = "AlignmentMotions", start = 16, length = 16, signed = false, factor = 1.0, unit = ""},
    {name = "PatternsLearned", start = 32, length = 16, signed = false, factor = 1.0, unit = ""},
    {name = "ZMinusMotions", start = 48, length = 16, signed = false, factor = 1.0, unit = ""},
  }},
  {name = "FT_MONITOR", base = 0x1C0, dlc = 8, sender = "FTSKILL", signals = {
    {name = "Monitor", start = 0, length = 8, signed = false, factor = 1.0, unit = "", values = {[0] = "contact-state map"}},
    {name = "Flags", start = 8, length = 8, signed = false, factor = 1.0, unit = ""},
    {name = "UnitX", start = 16, length = 8, signed = false, factor = 1.0, unit = ""},
    {name = "UnitY", start = 24, length = 8, signed = false, factor = 1.0, unit = ""},
    {name = "Label", start = 32, length = 8, signed = false, factor = 1.0, unit = ""},
    {name = "Distance", start = 40, length = 16, signed = false, factor = 0.000244140625, unit = "FS"},
    {name = "Sequence", start = 56, length = 8, signed = false, factor = 1.0, unit = ""},
  }},
  {name = "FT_IDENTITY", base = 0x1E0, dlc = 8, sender = "FTSKILL", signals = {
    {name = "Row", start = 0, length = 8, signed = false, factor = 1.0, unit = "", multiplexor = true, values = {[0] = "firmware", [1] = "commit", [2] = "configuration", [3] = "images"}},
    {name = "FirmwareMajor", mux = 0, start = 8, length = 8, signed = false, factor = 1.0, unit = ""},
    {name = "FirmwareMinor", mux = 0, start = 16, length = 8, signed = false, factor = 1.0, unit = ""},
    {name = "FirmwarePatch", mux = 0, start = 24, length = 8, signed = false, factor = 1.0, unit = ""},
    {name = "ProtocolVersion", mux = 0, start = 32, length = 8, signed = false, factor = 1.0, unit = ""},
    {name = "NodeId", mux = 0, start = 40, length = 8, signed = false, factor = 1.0, unit = ""},
    {name = "Strategy", mux = 0, start = 48, length = 8, signed = false, factor = 1.0, unit = "", values = {[0] = "neural network", [1] = "contact formation", [2] = "rigid impedance", [3] = "fuzzy stiffness", [4] = "stiffness policy"}},
    {name = "Monitors", mux = 0, start = 56, length = 8, signed = false, factor = 1.0, unit = ""},
    {name = "Commit", mux = 1, start = 8, length = 56, signed = false, factor = 1.0, unit = "", bytes = true},
    {name = "ConfigurationFlags", mux = 2, start = 8, length = 8, signed = false, factor = 1.0, unit = ""},
    {name = "ConfigurationLayout", mux = 2, start = 16, length = 16, signed = false, factor = 1.0, unit = ""},
    {name = "ConfigurationCrc32", mux = 2, start = 32, length = 32, signed = false, factor = 1.0, unit = ""},
    {name = "ImageCount", mux = 3, start = 8, length = 8, signed = false, factor = 1.0, unit = ""},
    {name = "MaxSectorErases", mux = 3, start = 32, length = 32, signed = false, factor = 1.0, unit = ""},
  }},
  {name = "FT_WRENCH_FORCE", base = 0x280, dlc = 8, sender = "FTSKILL", signals = {
    {name = "Fx", start = 0, length = 16, signed = true, factor = 0.01, unit = "N"},
    {name = "Fy", start = 16, length = 16, signed = true, factor = 0.01, unit = "N"},
    {name = "Fz", start = 32, length = 16, signed = true, factor = 0.01, unit = "N"},
    {name = "Sample", start = 48, length = 16, signed = false, factor = 1.0, unit = ""},
  }},
  {name = "FT_WRENCH_TORQUE", base = 0x290, dlc = 8, sender = "FTSKILL", signals = {
    {name = "Mx", start = 0, length = 16, signed = true, factor = 0.001, unit = "N.m"},
    {name = "My", start = 16, length = 16, signed = true, factor = 0.001, unit = "N.m"},
    {name = "Mz", start = 32, length = 16, signed = true, factor = 0.001, unit = "N.m"},
    {name = "Sample", start = 48, length = 16, signed = false, factor = 1.0, unit = ""},
  }},
  {name = "FT_TRANSFER", base = 0x580, dlc = 8, sender = "FTSKILL", segments = true, signals = {
    {name = "Command", start = 0, length = 8, signed = false, factor = 1.0, unit = "", multiplexor = true, values = {[65] = "begin accepted", [66] = "acknowledgement", [67] = "committed", [68] = "refused", [69] = "list entry", [70] = "list entry crc"}},
    {name = "AcceptedKind", mux = 65, start = 8, length = 8, signed = false, factor = 1.0, unit = ""},
    {name = "AcceptedLayout", mux = 65, start = 16, length = 16, signed = false, factor = 1.0, unit = ""},
    {name = "AcceptedLength", mux = 65, start = 32, length = 32, signed = false, factor = 1.0, unit = "B"},
    {name = "AckKind", mux = 66, start = 8, length = 8, signed = false, factor = 1.0, unit = ""},
    {name = "AckOffset", mux = 66, start = 32, length = 32, signed = false, factor = 1.0, unit = "B"},
    {name = "CommittedKind", mux = 67, start = 8, length = 8, signed = false, factor = 1.0, unit = ""},
    {name = "CommittedCrc32", mux = 67, start = 32, length = 32, signed = false, factor = 1.0, unit = ""},
    {name = "RefusedKind", mux = 68, start = 8, length = 8, signed = false, factor = 1.0, unit = ""},
    {name = "RefusedReason", mux = 68, start = 16, length = 8, signed = false, factor = 1.0, unit = "", values = {[1] = "unknown kind", [2] = "layout version", [3] = "size", [4] = "crc", [5] = "configuration mismatch", [6] = "busy", [7] = "store full", [8] = "out of sequence", [9] = "not authenticated"}},
    {name = "RefusedDetail", mux = 68, start = 32, length = 32, signed = false, factor = 1.0, unit = ""},
    {name = "EntryKind", mux = 69, start = 8, length = 8, signed = false, factor = 1.0, unit = ""},
    {name = "EntryLayout", mux = 69, start = 16, length = 16, signed = false, factor = 1.0, unit = ""},
    {name = "EntryLength", mux = 69, start = 32, length = 32, signed = false, factor = 1.0, unit = "B"},
    {name = "EntryCrcKind", mux = 70, start = 8, length = 8, signed = false, factor = 1.0, unit = ""},
    {name = "EntryCrc32", mux = 70, start = 32, length = 32, signed = false, factor = 1.0, unit = ""},
  }},
  {name = "ROBOT_TRANSFER", base = 0x600, dlc = 8, sender = "ROBOT", segments = true, signals = {
    {name = "Command", start = 0, length = 8, signed = false, factor = 1.0, unit = "", multiplexor = true, values = {[1] = "begin write", [2] = "end write", [3] = "abort", [4] = "begin read", [5] = "list", [6] = "where am I"}},
    {name = "WriteKind", mux = 1, start = 8, length = 8, signed = false, factor = 1.0, unit = ""},
    {name = "WriteLayout", mux = 1, start = 16, length = 16, signed = false, factor = 1.0, unit = ""},
    {name = "WriteLength", mux = 1, start = 32, length = 32, signed = false, factor = 1.0, unit = "B"},
    {name = "EndKind", mux = 2, start = 8, length = 8, signed = false, factor = 1.0, unit = ""},
    {name = "EndCrc32", mux = 2, start = 32, length = 32, signed = false, factor = 1.0, unit = ""},
    {name = "AbortKind", mux = 3, start = 8, length = 8, signed = false, factor = 1.0, unit = ""},
    {name = "ReadKind", mux = 4, start = 8, length = 8, signed = false, factor = 1.0, unit = ""},
    {name = "WhereKind", mux = 6, start = 8, length = 8, signed = false, factor = 1.0, unit = ""},
    {name = "WhereOffset", mux = 6, start = 32, length = 32, signed = false, factor = 1.0, unit = "B"},
  }},
  {name = "FT_HEARTBEAT", base = 0x700, dlc = 8, v1_dlc = 4, sender = "FTSKILL", signals = {
    {name = "NmtState", start = 0, length = 8, signed = false, factor = 1.0, unit = "", values = {[4] = "stopped", [5] = "operational", [127] = "pre-operational"}},
    {name = "Mode", start = 8, length = 8, signed = false, factor = 1.0, unit = "", values = {[0] = "idle", [1] = "acquiring knowledge base", [2] = "inserting", [3] = "monitoring", [4] = "stopped", [5] = "fault", [6] = "taring"}},
    {name = "UptimeS", start = 16, length = 16, signed = false, factor = 1.0, unit = "s"},
    {name = "ProtocolVersion", start = 32, length = 8, signed = false, factor = 1.0, unit = ""},
    {name = "Strategy", start = 40, length = 8, signed = false, factor = 1.0, unit = "", values = {[0] = "neural network", [1] = "contact formation", [2] = "rigid impedance", [3] = "fuzzy stiffness", [4] = "stiffness policy"}},
    {name = "Monitors", start = 48, length = 8, signed = false, factor = 1.0, unit = ""},
    {name = "Configuration", start = 56, length = 8, signed = false, factor = 1.0, unit = "", values = {[0] = "development defaults", [1] = "configured"}},
  }},
}

local f_message = ProtoField.string("ftskill.message", "Message")
local f_node = ProtoField.uint8("ftskill.node", "Node id")
local f_e2e = ProtoField.string("ftskill.e2e", "E2E check")
local fields = { f_message, f_node, f_e2e }
local by_base = {}
for _, m in ipairs(messages) do
  by_base[m.base] = m
  for _, s in ipairs(m.signals) do
    local abbr = "ftskill." .. string.lower(m.name) .. "." .. string.lower(s.name)
    if s.bytes then
      s.field = ProtoField.bytes(abbr, s.name)  -- wider than a Lua number holds exactly (FT_IDENTITY's commit)
    elseif s.signed then
      s.field = ProtoField.int32(abbr, s.name, base.DEC, s.values)
    else
      s.field = ProtoField.uint32(abbr, s.name, base.DEC, s.values)
    end
    table.insert(fields, s.field)
  end
  if m.segments then
    local prefix = "ftskill." .. string.lower(m.name)
    m.f_sequence = ProtoField.uint8(prefix .. ".sequence", "Sequence", base.DEC)
    m.f_data = ProtoField.bytes(prefix .. ".data", "Data")
    table.insert(fields, m.f_sequence)
    table.insert(fields, m.f_data)
  end
end
ftskill.fields = fields

local can_id_field = Field.new("can.id")

-- Intel (little-endian) signal: bit i of the signal is bit start+i of the payload.
local function extract(tvb, s)
  local raw = 0
  for i = 0, s.length - 1 do
    local bitpos = s.start + i
    local byte = tvb(math.floor(bitpos / 8), 1):uint()
    if math.floor(byte / 2 ^ (bitpos % 8)) % 2 == 1 then raw = raw + 2 ^ i end
  end
  if s.signed and raw >= 2 ^ (s.length - 1) then raw = raw - 2 ^ s.length end
  return raw
end

local function crc8_j1850_init0(bytes)
  local crc = 0
  for _, b in ipairs(bytes) do
    crc = bit.bxor(crc, b)
    for _ = 1, 8 do
      if bit.band(crc, 0x80) ~= 0 then
        crc = bit.band(bit.bxor(bit.lshift(crc, 1), 0x1D), 0xFF)
      else
        crc = bit.band(bit.lshift(crc, 1), 0xFF)
      end
    end
  end
  return crc
end

local function find_message(id)
  for node = 1, 15 do
    local m = by_base[id - node]
    if m ~= nil then return m, node end
  end
  return nil, nil
end

-- One signal: adds its tree item (with value table text and physical value); returns its part of
-- the info column (nil for Crc) and, for a Crc signal, the E2E verdict ("ok" or "bad crc").
local function dissect_signal(tvb, sub, m, s, id)
  local e2e = nil
  if s.name == "Crc" then
    local bytes = { id % 256, math.floor(id / 256) }
    for i = 1, m.dlc - 1 do table.insert(bytes, tvb(i, 1):uint()) end
    e2e = (crc8_j1850_init0(bytes) == tvb(0, 1):uint()) and "ok" or "bad crc"
  end
  local first = math.floor(s.start / 8)
  local last = math.floor((s.start + s.length - 1) / 8)
  if s.bytes then
    local range = tvb(first, last - first + 1)
    sub:add(s.field, range)
    return " " .. s.name .. "=" .. tostring(range:bytes()), nil
  end
  local raw = extract(tvb, s)
  local item = sub:add(s.field, tvb(first, last - first + 1), raw)
  local text = tostring(raw)
  if s.values ~= nil and s.values[raw] ~= nil then text = s.values[raw] end
  if s.factor ~= 1.0 then
    local phys = string.format("%.6g %s", raw * s.factor, s.unit)
    item:append_text(" (" .. phys .. ")")
    text = string.format("%.6g", raw * s.factor)
  end
  if s.name == "Crc" then return nil, e2e end
  return " " .. s.name .. "=" .. text, nil
end

function ftskill.dissector(tvb, pinfo, tree)
  local idf = can_id_field()
  if idf == nil then return 0 end
  local id = idf.value
  local m, node = find_message(id)
  if m == nil then return 0 end
  pinfo.cols.protocol = "ftskill"
  local sub = tree:add(ftskill, tvb(), "ftskill " .. m.name .. " (node " .. node .. ")")
  sub:add(f_message, m.name)
  sub:add(f_node, node)
  -- A version-1 FT_HEARTBEAT has 4 bytes: its signals past byte 3 are absent, not malformed.
  local v1 = m.v1_dlc ~= nil and tvb:len() == m.v1_dlc
  if tvb:len() ~= m.dlc and not v1 then
    sub:add_expert_info(PI_MALFORMED, PI_ERROR, "wrong length " .. tvb:len() .. ", expected " .. m.dlc)
    pinfo.cols.info = m.name .. " [wrong length]"
    return tvb:len()
  end
  local info = m.name
  local e2e = nil
  -- A multiplexed message: its multiplexor's value picks the signals present (mux = nil: always).
  local muxval = nil
  for _, s in ipairs(m.signals) do
    if s.multiplexor then muxval = extract(tvb, s) end
  end
  if m.segments and muxval ~= nil and muxval >= 128 then
    sub:add(m.signals[1].field, tvb(0, 1), muxval):append_text(" (data)")
    sub:add(m.f_sequence, tvb(0, 1), muxval - 128)
    sub:add(m.f_data, tvb(1, 7))
    pinfo.cols.info = m.name .. " Command=data Sequence=" .. (muxval - 128) .. " Data=" .. tostring(tvb(1, 7):bytes())
    return tvb:len()
  end
  if muxval ~= nil and m.signals[1].values[muxval] == nil then
    sub:add_expert_info(PI_MALFORMED, PI_ERROR, "unknown command " .. muxval)
  end
  for _, s in ipairs(m.signals) do
    if s.start + s.length > tvb:len() * 8 then break end  -- a version-1 frame ends here
    if s.mux == nil or s.mux == muxval then
      local part, check = dissect_signal(tvb, sub, m, s, id)
      if part ~= nil then info = info .. part end
      if check ~= nil then e2e = check end
    end
  end
  if e2e ~= nil then
    sub:add(f_e2e, e2e)
    if e2e ~= "ok" then sub:add_expert_info(PI_CHECKSUM, PI_ERROR, "E2E CRC mismatch") end
  end
  pinfo.cols.info = info
  return tvb:len()
end

local can_table = DissectorTable.get("can.id")
for _, m in ipairs(messages) do
  for node = 1, 15 do can_table:add(m.base + node, ftskill) end
end
