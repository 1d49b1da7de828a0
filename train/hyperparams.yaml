# PPO hyperparameters, keyed by environment id; `default` applies to every id
# and an id's entry overrides it key by key.  Read with yaml.safe_load only.
default:
  n_envs: 2
  vec_env: dummy            # dummy | subproc (dummy was faster on 2 cores)
  normalize: true           # VecNormalize observations and rewards
  init: none                # none | reference: kickstarted by the reference policy (bipeds.train.kickstart)
  total_timesteps: 400000
  policy: MlpPolicy
  net_arch: [64, 64]
  log_std_init: -1.5        # exploration std 0.22 of full torque: std 1 (SB3's default) is the whole torque limit
  learning_rate: 3.0e-4
  n_steps: 1024
  batch_size: 128
  n_epochs: 10
  gamma: 0.995              # a 200-step (1.7 s) horizon at the 120 Hz control rate
  gae_lambda: 0.95
  clip_range: 0.2
  ent_coef: 0.0
  eval_freq: 20000          # environment steps between evaluations
  eval_episodes: 10
  checkpoint_freq: 100000

# The balancing tasks (drop, balance) pay half of each step's reward only while
# the body has been balanced and still for 0.25 s (bipeds.envs.rewards); these
# agents get 600k steps.
bipeds/M2D2Link-Drop-v0: {total_timesteps: 1000000, log_std_init: -2.8}  # the extension, as for its balance
# m2d-2link's extension is a position servo: exploration std 0.22 of its travel lifts the pad off the
# ground every few steps, so the body is never balanced for 0.25 s and the success term never pays
# (600k steps at the default std learnt a chatter that earns the shaping alone: 252 of 600)
bipeds/M2D2Link-Balance-v0: {total_timesteps: 1000000, log_std_init: -2.8}
bipeds/M2D3Link-Drop-v0: {total_timesteps: 1200000}
bipeds/M2D3Link-Balance-v0: {total_timesteps: 1200000}  # still rising at 600k (success 20 %)
bipeds/M2D4Link-Drop-v0: {total_timesteps: 600000}
bipeds/M2D4Link-Balance-v0: {total_timesteps: 600000}
# the bipeds stand with a few N m at the hips: exploration std 0.06 of the
# 115-135 N m hip limit (7-8 N m) instead of 0.22 (25-30 N m) lets them keep their feet, standing and landing
bipeds/B2D5Link-Balance-v0: {total_timesteps: 600000, log_std_init: -2.8}
bipeds/B2D7Link-Balance-v0: {total_timesteps: 600000, log_std_init: -2.8}
bipeds/B2D5Link-Drop-v0: {total_timesteps: 600000, log_std_init: -2.8}
bipeds/B2D7Link-Drop-v0: {total_timesteps: 600000, log_std_init: -2.8}
bipeds/B2D3Link-Balance-v0: {total_timesteps: 600000, log_std_init: -2.8}
# plain PPO (600k steps) and the kickstart (400k) left B2D3Link's drop at 0 %: it is fine-tuned from the shipped
# B2D3Link-Balance agent (--resume train/agents/B2D3Link-Balance-v0/model.zip), a curriculum from standing to landing
bipeds/B2D3Link-Drop-v0: {total_timesteps: 400000}
bipeds/BF2D3Link-Balance-v0: {total_timesteps: 600000, log_std_init: -2.8}
# the walkers learn their gait between 300k and 1M steps
bipeds/B2D5Link-Walk-v0: {total_timesteps: 1200000}
# B2D3Link-Walk has no agent: plain PPO (1.2M steps planned) held a return of 120-147 of 1 440 from 100k to 840k
# steps, 0 % success; kickstarted (init: reference) with log_std_init -2.8, 42-107 and 0 % to 880k
bipeds/B2D7Link-Walk-v0: {total_timesteps: 1200000}
# plain PPO on B2D5Link's incline stayed at 0 % success to 860k steps (return 100-380 of 1 440): it is
# fine-tuned from the shipped B2D5Link-Walk agent instead (--resume train/agents/B2D5Link-Walk-v0/model.zip),
# a curriculum from level ground to the 5 deg slope; these are its steps after the walk agent's
bipeds/B2D5Link-Incline-v0: {total_timesteps: 400000}
bipeds/B2D7Link-Incline-v0: {total_timesteps: 1200000}
# the monopeds' hops (bipeds.envs.hopping) are hard exploration problems: a hop needs a timed thrust and a
# foot placed ahead in flight before forward speed pays; the walkers' 1.2M steps
bipeds/M2D2Link-Walk-v0: {total_timesteps: 1200000}
bipeds/M2D3Link-Walk-v0: {total_timesteps: 1200000}
bipeds/M2D4Link-Walk-v0: {total_timesteps: 1200000}
# the 2-link monoped's hops up the slope and the stairs are fine-tuned from its shipped walk agent (--resume
# train/agents/M2D2Link-Walk-v0/model.zip), as B2D5Link's incline: these are their steps after the walk agent's
bipeds/M2D2Link-Incline-v1: {total_timesteps: 400000}
bipeds/M2D2Link-Stairs-v0: {total_timesteps: 400000}
# the jointed monopeds' hops up the slope and B2D5Link's stairs, fine-tuned from the shipped walk agents the same way
bipeds/M2D3Link-Incline-v1: {total_timesteps: 400000}
bipeds/M2D4Link-Incline-v1: {total_timesteps: 400000}
bipeds/B2D5Link-Stairs-v0: {total_timesteps: 400000}
# fine-tuned the same way (400k steps after the agent they start from): the monopeds' drops onto a slope from their
# shipped drop agents, B2D7Link's and M2D4Link's stairs from their walk agents, M2D3Link's stairs from its incline hop
bipeds/M2D2Link-SlopeDrop-v0: {total_timesteps: 400000}
bipeds/M2D3Link-SlopeDrop-v0: {total_timesteps: 400000}
bipeds/M2D4Link-SlopeDrop-v0: {total_timesteps: 400000}
bipeds/B2D7Link-Stairs-v0: {total_timesteps: 400000}
bipeds/M2D4Link-Stairs-v0: {total_timesteps: 400000}
bipeds/M2D3Link-Stairs-v0: {total_timesteps: 400000}
