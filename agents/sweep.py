"""`python -m agents.sweep`: the Ray Tune sweep's command (agents.training.sweep)."""

from agents.training.sweep import main

if __name__ == "__main__":
    main()
