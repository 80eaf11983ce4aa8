"""`python -m agents.paper`: reproduce the paper (agents.paper.reproduce)."""

from agents.paper.reproduce import main

if __name__ == "__main__":
    main()
