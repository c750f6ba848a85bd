"""IkeaBot: automated furniture assembly (ICRA 2013) reimplemented."""
