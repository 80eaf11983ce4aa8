"""`python -m agents.evaluate`: the paper's Table I experiments' command (agents.paper.evaluate)."""

from agents.paper.evaluate import main

if __name__ == "__main__":
    main()
