# An operator whose attention lapses.
description: "distracted: lapses of attention (stale perception for 1-2 s) about every 10 s, and intent changes"
sources:
  lapse_rate: "a choice after studies of mind wandering in sustained tasks (lapses every few to tens of seconds)"
  lapse_time: "a choice: 1-2 s of stale perception per lapse"
  change_rate: "a choice: one hesitation, reversal or detour every 20 s on average"
human:
  lapse_rate: 0.1
  lapse_time: [1.0, 2.0]
  change_rate: 0.05
