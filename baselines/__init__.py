"""Reference controllers, written only against the public controller interface."""
