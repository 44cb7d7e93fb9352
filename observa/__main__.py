"""``python -m observa`` runs the command-line interface."""

from observa.cli import main

if __name__ == "__main__":
    main()
