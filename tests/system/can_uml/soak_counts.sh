# Sourced by soak.sh and soak_tap.sh: the check that every fix the service published reached
# CAN, from the three records each soak keeps (bash; no process substitution: UML's /dev has no
# /dev/fd).
#   soak_fix_counts SOAK_JSON BRIDGE_LOG CANDUMP_LOG
# sets published (soak.mjs's count of the service's fixes), received, sent, dropped, skipped
# (irpos-can-bridge's "stopped:" line: skipped = fixes a newer one replaced in its latest-wins
# slot before the CAN thread took them), pos, ori, qual, set, stat (frames per CAN id on vcan0)
# and lost (candump's DROPCOUNT lines), and appends each disagreement to the array `problems`:
# published = received = sent, nothing dropped, one position, orientation, quality and LED-set
# frame per fix sent, no frame lost by candump. Where received falls short, the message splits
# the difference: skipped (the bridge's CAN thread was late: starved of CPU) and `unaccounted`
# (published, neither received nor skipped: lost on DDS's way to the bridge).
soak_fix_counts() {
  local soak_json=$1 bridge_log=$2 candump_log=$3 counts n
  published=$(node -e 'console.log(JSON.parse(require("fs").readFileSync(process.argv[1])).fixes_published ?? "")' "$soak_json" 2> /dev/null)
  counts=$(sed -n 's/.*stopped: \([0-9]*\) fixes received, \([0-9]*\) sent, \([0-9]*\) dropped, \([0-9]*\) skipped.*/\1 \2 \3 \4/p' "$bridge_log")
  read -r received sent dropped skipped <<< "$counts"
  pos=$(grep -c " vcan0 300#" "$candump_log")
  ori=$(grep -c " vcan0 301#" "$candump_log")
  qual=$(grep -c " vcan0 302#" "$candump_log")
  stat=$(grep -c " vcan0 303#" "$candump_log")
  set=$(grep -c " vcan0 304#" "$candump_log")
  lost=$(grep -c DROPCOUNT "$candump_log")
  unaccounted=
  [ -n "$published" ] && [ -n "${received:-}" ] && [ -n "${skipped:-}" ] &&
    unaccounted=$((published - received - skipped))
  [ -n "$published" ] || problems+=("no published count from soak.mjs")
  [ -n "${received:-}" ] || problems+=("no 'stopped:' line in $bridge_log")
  [ "${received:-x}" = "$published" ] ||
    problems+=("the service published ${published:-?} fixes, the bridge received ${received:-?}: ${skipped:-?} replaced in its latest-wins slot (fixes_skipped), ${unaccounted:-?} lost on the way")
  [ "${sent:-x}" = "${received:-y}" ] || problems+=("the bridge received ${received:-?} fixes, sent ${sent:-?}")
  [ "${dropped:-x}" = 0 ] || problems+=("the bridge dropped ${dropped:-?} fixes")
  for n in "$pos" "$ori" "$qual" "$set"; do
    [ "$n" = "${sent:-x}" ] ||
      problems+=("vcan0 has $pos position, $ori orientation, $qual quality, $set LED-set frames for ${sent:-?} fixes sent")
  done
  [ "$lost" = 0 ] || problems+=("candump reported lost frames ($lost DROPCOUNT lines)")
}

# The counts as the first lines of can_soak.json's object (the caller adds its own and closes it).
soak_fix_counts_json() {
  printf '{"fixes_published": %s, "bridge_received": %s, "bridge_skipped": %s, "unaccounted": %s,\n' \
    "${published:-null}" "${received:-null}" "${skipped:-null}" "${unaccounted:-null}"
  printf ' "bridge_sent": %s, "bridge_dropped": %s, "candump_drop_reports": %s,\n' \
    "${sent:-null}" "${dropped:-null}" "$lost"
  printf ' "can_frames": {"position": %s, "orientation": %s, "quality": %s, "led_set": %s, "status": %s},\n' \
    "$pos" "$ori" "$qual" "$set" "$stat"
}

# The problems as the JSON array that closes can_soak.json's object.
soak_problems_json() {
  local p sep=''
  printf ' "problems": ['
  for p in "${problems[@]}"; do printf '%s"%s"' "$sep" "$p"; sep=', '; done
  printf ']}\n'
}
