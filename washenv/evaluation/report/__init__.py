"""What an evaluation reports: report.md's tables and markdown, the figures, and the
leaderboard."""
