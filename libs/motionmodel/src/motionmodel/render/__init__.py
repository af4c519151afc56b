"""Preview images and animations."""
