"""Stage `eval`: ADD-AUC evaluation, the hand x clip heatmap, rollout videos."""
