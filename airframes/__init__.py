"""Airframe data (a package only so that it installs as package data: see unicontrol_data)."""
