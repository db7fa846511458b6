"""The loop that composes controller, allocation and link, and what a flight leaves behind."""
