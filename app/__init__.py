"""visilab's front end: the command line and the Dear PyGui study app."""
