"""Stage `rl`: the bimanual environment, rewards, curricula and PPO training."""
