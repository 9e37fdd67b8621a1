"""``python -m des_auv``: the des-auv command line (:func:`des_auv.cli.main`)."""

from .cli import main

raise SystemExit(main())
