# operators: who is helped by what, on which controller. The heavy device of
# AssistedIntent-v1 (target damping 40 N s/m; the human's direction and pace drawn
# and hidden), 10 s episodes; every controller x assist x operator x world x 5 seeds
# (630 rows), three groups over a delayed channel (150 rows), and AssistedGoal-v1's
# follower, boosted follower, goal inference, its blend and the two learned assists
# for each controller, preset and pilot (525 rows).
#   assist: off (no field), field (the papers' velocity field in full, along the
#   task's direction: it knows the contour, not the human), policy (the shipped assist
#   policy, agents/policies/assist_intent_ppo, which infers the human's intent).
#   operator: the five presets of configs/operators/, and the expert through the two
#   corrupted pilots of shared-autonomy research (laggy, noisy).
#   world: free space, and the pymunk groove along the contour.
version: 1
description: "controllers x assist x operator presets and pilots x worlds x 5 seeds"
groups:
  - name: operators
    env: TeleopGym/AssistedIntent-v1
    config: {episode_length: 10.0}
    seeds: 5
    axes:
      controller: [mif, umif, spsd]
      assist:
        "off": {policy: no_assist}
        field: {policy: full_assist}
        policy: {policy: "policy:assist_intent_ppo"}
      operator:
        expert: expert
        novice: novice
        tremor: tremor
        fatigued: fatigued
        distracted: distracted
        expert_laggy: {config: {human_presets: [expert], operator: {pilot: {type: laggy}}}}
        expert_noisy: {config: {human_presets: [expert], operator: {pilot: {type: noisy}}}}
      world: [free, groove]
  # over a delayed channel (docs/delay.md): the one-way delay drawn per episode in
  # [0, 0.2] s, the agent (here: the scripted human, or an assist beside it) at the
  # master site, seeing the slave late
  - name: delay_operator
    env: TeleopGym/ContourFollowingDelay-v0
    config: {episode_length: 10.0}
    seeds: 5
    axes:
      controller: [mif, umif, spsd]
      operator: [expert, novice]
  # the passivity tools on MIF in the groove (the assist axis carries the tool)
  - name: delay_tools
    env: TeleopGym/ContourFollowingDelay-v0
    config: {episode_length: 10.0, controller: mif, world: {type: groove},
             randomize: {offset: 0.005}}
    seeds: 5
    axes:
      assist:
        none: {config: {channel: {passivity: none}}}
        wave: {config: {channel: {passivity: wave, wave_filter: 20.0}}}
        tdpa: {config: {channel: {passivity: tdpa}}}
      operator: [expert, novice]
  - name: delay_assist
    env: TeleopGym/AssistedIntentDelay-v0
    config: {episode_length: 10.0}
    seeds: 5
    axes:
      controller: [mif, umif, spsd]
      assist:
        "off": {policy: no_assist}
        field: {policy: full_assist}
        scripted: {policy: scripted_assist}
      operator: [expert, novice]
  # which station (AssistedGoal-v1, 10 s): the followers, goal inference, its blend and
  # the learned assists (the residual on the blend, the station ensemble) beside no
  # assist, for every controller, preset and pilot
  - name: goal
    env: TeleopGym/AssistedGoal-v1
    config: {episode_length: 10.0}
    seeds: 5
    axes:
      controller: [mif, umif, spsd]
      assist:
        "off": {policy: no_assist}
        scripted: {policy: scripted_assist}
        boosted: {policy: boosted_follower}
        goal_inference: {policy: goal_inference_assist}
        blend: {policy: goal_blend_assist}
        policy: {policy: "policy:legacy/assist_goal_v1_dagger"}
        ensemble: {policy: "policy:legacy/assist_goal_v1_station_ensemble"}  # six station students
      operator:
        expert: expert
        novice: novice
        fatigued: fatigued
        expert_laggy: {config: {human_presets: [expert], operator: {pilot: {type: laggy}}}}
        expert_noisy:
          config: {human_presets: [expert], operator: {pilot: {type: noisy, probability: 0.3}}}
