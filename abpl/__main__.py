from abpl.cli import main

raise SystemExit(main())
