env_id: bipeds/B2D3Link-Drop-v0
seed: 0
command: bipeds train bipeds/B2D3Link-Drop-v0 --seed 0 --no-progress --resume train/agents/B2D3Link-Balance-v0/model.zip
  --set total_timesteps=400000
resumed_from: train/agents/B2D3Link-Balance-v0/model.zip
hyperparameters:
  n_envs: 2
  vec_env: dummy
  normalize: true
  init: none
  total_timesteps: 400000
  policy: MlpPolicy
  net_arch:
  - 64
  - 64
  log_std_init: -1.5
  learning_rate: 0.0003
  n_steps: 1024
  batch_size: 128
  n_epochs: 10
  gamma: 0.995
  gae_lambda: 0.95
  clip_range: 0.2
  ent_coef: 0.0
  eval_freq: 20000
  eval_episodes: 10
  checkpoint_freq: 100000
shipped:
  return_mean: 374.28627930000005
  success_rate: 1.0
  timesteps: 480000
