# smoke: seconds. Two controllers driven by the scripted expert, and the assist off and
# on under a novice, 2 s episodes, 2 seeds (8 rows). CI runs it on both backends.
version: 1
description: "seconds: a check that the suite machinery runs end to end"
groups:
  - name: operator
    env: TeleopGym/ContourFollowing-v2
    config: {episode_length: 2.0}
    seeds: 2
    axes:
      controller: [mif, spsd]
      operator: [expert]
  - name: assist
    env: TeleopGym/AssistedContour-v2
    config: {episode_length: 2.0}
    seeds: 2
    axes:
      assist:
        "off": {policy: no_assist}
        field: {policy: full_assist}
      operator: [novice]
