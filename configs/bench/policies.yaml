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
  # the assist benchmark's headline (docs/scoring.md): which station the human is after;
  # every baseline on each controller with the default presets, and MIF through the
  # corrupted pilots (laggy at 0.8, noisy at 0.3 as in Reddy et al. 2018)
  - name: goal
    env: TeleopGym/AssistedGoal-v1
    seeds: 5
    axes:
      controller: [mif, umif, spsd]
      assist: &goal_assists
        "off": {policy: no_assist}
        field: {policy: full_assist}
        pull: {policy: "constant:1,0,0,0"}  # the best constant of an 81-action sweep
        scripted: {policy: scripted_assist}
        boosted: {policy: boosted_follower}  # a power assist: 1.25 x the slave's speed
        goal_inference: {policy: goal_inference_assist}
        blend: {policy: goal_blend_assist}  # goal inference blended with the power assist
        policy: {policy: "policy:legacy/assist_goal_v1_dagger"}  # the learned assist (DAgger, a residual on the blend)
        ensemble: {policy: "policy:legacy/assist_goal_v1_station_ensemble"}  # six station students as one (DAgger)
        oracle: {policy: oracle_assist}  # reads the hidden goal: the 100 of the scale
      operator:
        mix: {config: {}}
  - name: goal_pilots
    env: TeleopGym/AssistedGoal-v1
    seeds: 5
    axes:
      controller: [mif]
      assist: *goal_assists
      operator:
        laggy: {config: {operator: {pilot: {type: laggy}}}}
        noisy: {config: {operator: {pilot: {type: noisy, probability: 0.3}}}}
