# dem
