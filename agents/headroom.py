"""`python -m agents.headroom`: the headroom measurement's command (agents.evaluation.headroom)."""

from agents.evaluation.headroom import main

if __name__ == "__main__":
    main()
