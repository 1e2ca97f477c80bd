# policies: the shipped policies of agents/policies/ against the scripted baselines,
# on the tasks they were trained for, full-length episodes (30 s), 5 seeds; the assist
# cells' rows carry the normalised score where configs/references/ has the cell.
version: 1
description: "the shipped operator and assist policies against the scripted baselines"
groups:
  - name: operator
    env: TeleopGym/ContourFollowing-v2
    seeds: 5
    labels: {assist: "off"}
    axes:
      controller: [mif]
      operator:
        ppo: {policy: "policy:operator_ppo"}
        expert: {policy: "human:expert"}
        novice: {policy: "human:novice"}
        zero: {policy: zero}
  - name: assist
    env: TeleopGym/AssistedIntent-v1
    seeds: 5
    axes:
      assist:
        "off": {policy: no_assist}
        field: {policy: full_assist}
        scripted: {policy: scripted_assist}
        policy: {policy: "policy:assist_intent_ppo"}
        oracle: {policy: oracle_assist}  # reads the hidden intent: the 100 of the scale
      operator: [expert, novice, fatigued, tremor, distracted]
