"""rotblade.models.beams"""
