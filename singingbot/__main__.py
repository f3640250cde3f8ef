from singingbot.cli import entry

entry()
