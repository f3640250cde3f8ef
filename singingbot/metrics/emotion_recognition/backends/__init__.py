"""The emotion-recognition backends of EDR, one file each (``--emotion-backend NAME``; each file's ``PLUGIN``)."""
