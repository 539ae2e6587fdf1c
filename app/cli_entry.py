"""``python -m app.cli_entry`` runs the CLI (same as the ``stabdb`` script)."""

from app.cli import main

if __name__ == "__main__":
    main()
