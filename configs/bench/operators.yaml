# operators: who is helped by what, on which controller. The heavy device of
# AssistedIntent-v1 (target damping 40 N s/m; the human's direction and pace drawn
# and hidden), 10 s episodes; every controller x assist x operator x world x 5 seeds
# (630 rows).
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
