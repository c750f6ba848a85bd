"""`python -m ikeabot`: the `ikeabot` command."""

from ikeabot.cli import main

raise SystemExit(main())
