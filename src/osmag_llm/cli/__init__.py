"""The ``osmag`` command line tool."""
