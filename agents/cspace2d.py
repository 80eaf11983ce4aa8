"""`python -m agents.cspace2d`: the paper's 2-D C-space study's command (agents.paper.cspace2d)."""

from agents.paper.cspace2d import main

if __name__ == "__main__":
    main()
