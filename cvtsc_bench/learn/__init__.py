"""Learning: PPO with adaptive discounting and return scaling (paper Sec. III), CLI ``train``."""
